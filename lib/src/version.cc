#include "wip/version.h"

// The project's version, defined for the library's sources alone (lib/CMakeLists.txt).
#ifndef WIP_VERSION
#define WIP_VERSION "0.0.0"
#endif

namespace wip {

const char* LibraryVersion() { return WIP_VERSION; }

}  // namespace wip
