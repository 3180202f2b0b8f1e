// Checks of the whole options database around read_config: a run needs a
// scene; an option no one read is a typo (the PETSc ones too, -ts_tpye); a
// restart takes the options its checkpoint was written with.
#pragma once
#include <string>
#include <vector>

#include <petscsys.h>

namespace csph {

// Throws UserError "no scene given: use -options_file options/SCENE.opts
// (scenes: ...)" when neither a scene nor a restart is given.
PetscErrorCode require_scene();

// After the set-up (every option PETSc reads at start-up has been read): the
// options no one used, in one line -- an error (exit 2) unless mode is
// "warn". Options PETSc reads only later (-log_view, -ts_view, -malloc_dump,
// ...) are not counted.
PetscErrorCode check_unused_options(MPI_Comm comm, const std::string &mode);

// A restart: the options stored in the checkpoint (text as PetscOptionsGetAll
// writes it) enter the database unless given again; *warnings: one line for
// each physics, resolution or step option that differs from the
// checkpoint's (shown once the checkpoint has been verified). Run-control
// options (output names, monitors, threads, the final time) may differ
// silently. *restored: the options taken from the checkpoint.
PetscErrorCode restore_options(const std::string &checkpoint, const std::string &stored, std::vector<std::string> *warnings,
                               int *restored);

} // namespace csph
