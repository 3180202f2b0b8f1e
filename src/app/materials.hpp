// The material table's options: -csph_material_NAME_KEY, from the command
// line / scene first, then the -csph_materials_file. Every key is validated
// (finite, in range); a key that is not one of material_keys() is refused,
// whether the material is used or not.
#pragma once
#include <string>
#include <vector>

#include <petscsys.h>

#include "physics/material.hpp"

namespace csph {

// The keys of a material (eos, rho0, c0, ...).
const std::vector<std::string> &material_keys();

// Reads and validates material `name`; used_by: the body option that names
// it (for the messages). rho0: the reference density the material declares
// (0 if none; an ideal gas may declare one), for the body density check.
PetscErrorCode read_material(PetscOptions file, const std::string &name, const std::string &used_by, double gas_gamma,
                             Material *m, double *rho0);

// Throws UserError on a -csph_material_ option of db (NULL: the global
// database) that nothing read and whose key is not a material key (a
// misspelt key, -csph_material_copper_yeild). where: " in FILE" or "".
PetscErrorCode check_material_keys(PetscOptions db, const std::string &where);

// -help: the material keys with what they mean.
PetscErrorCode material_help(MPI_Comm comm, const std::string &materials_file);

} // namespace csph
