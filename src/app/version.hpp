// The csph version: `git describe` of the source at build time
// (cmake/csph_version.cmake), or the fallback outside a git checkout.
#pragma once

namespace csph {

const char *csph_version();

} // namespace csph
