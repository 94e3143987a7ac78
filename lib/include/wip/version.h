// The version of the library, the program and the Python module: one number, the project's
// (CMakeLists.txt `project(wip VERSION ...)`), compiled into the library alone
// (lib/src/version.cc).
#pragma once

namespace wip {

// As written into every file's provenance, `wip --version` and wip.__version__.
const char* LibraryVersion();

}  // namespace wip
