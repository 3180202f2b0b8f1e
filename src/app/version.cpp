#include "app/version.hpp"

#include "csph_version.h" // generated in the build tree at every build

namespace csph {

const char *csph_version() { return CSPH_VERSION; }

} // namespace csph
