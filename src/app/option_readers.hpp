// The readers every options block uses: a number's text checked before
// PETSc parses it (PETSc's own message names no option), and the one-line
// UserError of a value out of range or not among the allowed choices.
#pragma once
#include <string>
#include <vector>

#include <petscsys.h>

namespace csph {

// Throws UserError "OPTION: must be ALLOWED (got VALUE)" unless ok.
void require(bool ok, const std::string &option, const std::string &allowed, double got);
// Throws UserError "OPTION: unknown value 'VALUE' (allowed: ...)" unless value is allowed.
void require_choice(const std::string &option, const std::string &value, const std::vector<std::string> &allowed);
std::string join(const std::vector<std::string> &v, const char *sep = ", ");

enum class Number { real, integer, real_array };
// The text of option opt in db (NULL: the global database), if set, must be
// a number of the kind (PETSc takes an option without a value as not set).
PetscErrorCode check_number(PetscOptions db, const std::string &opt, Number kind);

// Options inside a PetscOptionsBegin block: checked, read, listed by -help.
PetscErrorCode real_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, double *value,
                           PetscBool *set = NULL);
PetscErrorCode int_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, PetscInt *value);
PetscErrorCode bool_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, PetscBool *value);
PetscErrorCode string_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, std::string *value);
// Up to 8 comma-separated values (PETSc drops those beyond the buffer
// silently: the callers check the count). -help shows the default as text
// ("(none)" when empty) instead of PETSc's first buffer element.
PetscErrorCode real_array_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help,
                                 std::vector<double> *v);

// The names of the options of db (NULL: the global database) that no one
// has read yet, each without its leading '-'.
PetscErrorCode unread_options(PetscOptions db, std::vector<std::string> *names);

} // namespace csph
