#include "app/option_readers.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

#include "errors.hpp"

namespace csph {

std::string join(const std::vector<std::string> &v, const char *sep)
{
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? sep : "") + v[k];
  return s;
}

void require(bool ok, const std::string &option, const std::string &allowed, double got)
{
  if (!ok) {
    std::ostringstream s;
    s << option << ": must be " << allowed << " (got " << got << ")";
    throw UserError(s.str());
  }
}

void require_choice(const std::string &option, const std::string &value, const std::vector<std::string> &allowed)
{
  if (std::find(allowed.begin(), allowed.end(), value) == allowed.end())
    throw UserError(option + ": unknown value '" + value + "' (allowed: " + join(allowed) + ")");
}

// PETSc's message for a malformed number does not name the option, and it
// takes an option given without a value as not given: check the text of a
// numeric option first (each comma-separated item of an array).
PetscErrorCode check_number(PetscOptions db, const std::string &opt, Number kind)
{
  PetscFunctionBeginUser;
  char buf[PETSC_MAX_PATH_LEN] = "";
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsGetString(db, NULL, opt.c_str(), buf, sizeof buf, &set));
  if (!set) PetscFunctionReturn(0);
  const std::string text = buf;
  if (text.empty()) throw UserError(opt + ": needs a value");
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = kind == Number::real_array ? text.find(',', start) : std::string::npos;
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char *end = nullptr;
    bool range = true;
    if (kind == Number::integer) {
      const long long v = std::strtoll(item.c_str(), &end, 10);
      range = v >= PETSC_MIN_INT && v <= PETSC_MAX_INT;
    } else {
      (void)std::strtod(item.c_str(), &end);
    }
    const bool keyword = item.rfind("PETSC_", 0) == 0; // PETSC_DEFAULT, PETSC_INFINITY, ...
    if (!keyword && (item.empty() || *end != '\0' || !range))
      throw UserError(opt + ": " + (kind == Number::integer ? "not an integer" : kind == Number::real ? "not a number" : "not a comma-separated list of numbers") +
                      " (got '" + text + "')");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode real_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, double *value, PetscBool *set)
{
  PetscFunctionBeginUser;
  PetscCall(check_number(NULL, opt, Number::real));
  PetscReal v = *value;
  PetscCall(PetscOptionsReal(opt.c_str(), help, "csph", v, &v, set));
  *value = v;
  PetscFunctionReturn(0);
}

PetscErrorCode int_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, PetscInt *value)
{
  PetscFunctionBeginUser;
  PetscCall(check_number(NULL, opt, Number::integer));
  PetscCall(PetscOptionsInt(opt.c_str(), help, "csph", *value, value, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode bool_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, PetscBool *value)
{
  PetscFunctionBeginUser;
  char buf[64] = "";
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsGetString(NULL, NULL, opt.c_str(), buf, sizeof buf, &set));
  if (set && *buf) {
    std::string v = buf;
    for (char &c : v) c = (char)std::tolower((unsigned char)c);
    require_choice(opt, v, {"true", "false", "yes", "no", "on", "off", "1", "0"});
  }
  PetscCall(PetscOptionsBool(opt.c_str(), help, "csph", *value, value, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode string_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, std::string *value)
{
  PetscFunctionBeginUser;
  char buf[PETSC_MAX_PATH_LEN];
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsString(opt.c_str(), help, "csph", value->c_str(), buf, sizeof buf, &set));
  if (set) *value = buf;
  PetscFunctionReturn(0);
}

PetscErrorCode real_array_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, std::vector<double> *v)
{
  PetscFunctionBeginUser;
  if (PetscOptionsObject->printhelp) { // the default as text: PETSc would print an unset buffer element
    std::ostringstream s;
    for (size_t k = 0; k < v->size(); ++k) s << (k ? "," : "") << (*v)[k];
    std::string text = v->empty() ? "(none)" : s.str();
    char scratch[PETSC_MAX_PATH_LEN];
    PetscCall(PetscOptionsString(opt.c_str(), help, "csph", text.c_str(), scratch, sizeof scratch, NULL));
  }
  PetscReal buf[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  PetscInt n = 8;
  PetscBool set = PETSC_FALSE;
  PetscCall(check_number(NULL, opt, Number::real_array));
  PetscCall(PetscOptionsGetRealArray(NULL, NULL, opt.c_str(), buf, &n, &set));
  if (set) v->assign(buf, buf + n);
  PetscFunctionReturn(0);
}

PetscErrorCode unread_options(PetscOptions db, std::vector<std::string> *out)
{
  PetscFunctionBeginUser;
  PetscInt n = 0;
  char **names = NULL, **values = NULL;
  PetscCall(PetscOptionsLeftGet(db, &n, &names, &values));
  out->clear();
  for (PetscInt i = 0; i < n; ++i) out->push_back(names[i][0] == '-' ? names[i] + 1 : names[i]);
  PetscCall(PetscOptionsLeftRestore(db, &n, &names, &values));
  PetscFunctionReturn(0);
}

} // namespace csph
