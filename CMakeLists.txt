cmake_minimum_required(VERSION 3.18)
project(wip VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Symbolic-numeric analysis of the wheeled inverted pendulum")

# Options default to on only when wip is the top-level project (fmt's practice).
set(WIP_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(WIP_IS_TOP_LEVEL ON)
endif()
option(WIP_BUILD_TESTS "Build the GoogleTest suite" ${WIP_IS_TOP_LEVEL})
option(WIP_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(WIP_BUILD_CLI "Build the wip command-line program" ${WIP_IS_TOP_LEVEL})
option(WIP_WERROR "Treat warnings as errors" ${WIP_IS_TOP_LEVEL})
option(WIP_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# -march=native: for benchmarks only. The default build already reaches AVX2 and AVX-512 in the
# ensemble engine by run-time dispatch; a native build compiles everything else for the machine too.
option(WIP_NATIVE "Build for this machine's instruction set (-march=native)" OFF)
option(WIP_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)
# The Python module (python/): built when Python 3, NumPy and pybind11 are found. Never with the
# sanitizers: an ASan-instrumented extension cannot be imported into the distribution's python3.
option(WIP_PYTHON "Build the wip Python module (pybind11)" ${WIP_IS_TOP_LEVEL})

# ccache (Debian ccache) when installed: a rebuild of unchanged sources, a second build tree (the
# sanitizer pass, a worktree) and CI's next run cost a cache look-up each, not a compile.
find_program(WIP_CCACHE ccache)
if(WIP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # Paths under the source tree hashed relative to the build tree, and the build tree's own path
  # left out, so that a fresh clone elsewhere (CI) finds what this one compiled.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_NOHASHDIR=1 ${WIP_CCACHE})
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra)
if(WIP_NATIVE)
  # With FMA available GCC would contract a * b + c in the scalar engine but not in the ensemble
  # engine's lanes (-ffp-contract=off there): the lanes would no longer decide as the scalar engine.
  add_compile_options(-march=native -ffp-contract=off)
endif()
if(WIP_WERROR)
  add_compile_options(-Werror)
endif()
if(WIP_SANITIZE)
  # GCC 12's -Wmaybe-uninitialized misfires on std::variant moves once the sanitizers instrument
  # them (seen in lib/src/soft/); the Release build keeps the warning as an error.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
# Highway (Debian libhwy-dev): the ensemble engine's SIMD lanes, dispatched at run time.
find_package(hwy REQUIRED)
# GiNaC (Debian libginac-dev) has no CMake package: pkg-config finds it. Only the symbolic layer,
# lib/src/symbolic/, includes its headers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)

if(WIP_PYTHON AND WIP_SANITIZE)
  message(STATUS "wip: WIP_PYTHON is ignored with WIP_SANITIZE (an ASan module cannot be imported)")
  set(WIP_PYTHON OFF)
endif()
add_subdirectory(lib)
if(WIP_BUILD_CLI OR WIP_PYTHON)
  # front/: the JSON of every result, shared by the CLI and the Python module (nlohmann_json).
  find_package(nlohmann_json REQUIRED)
  add_subdirectory(front)
endif()
if(WIP_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  # `mpirun -n N wip basin|map|sweep|cycle` over MPI ranks (analysis/mpi_session.h): on when MPI
  # (Open MPI, Debian libopenmpi-dev) is found. Only the CLI links MPI; the library has none.
  # FindMPI looks only for the enabled languages' bindings: the C API (which C++ calls) needs C.
  enable_language(C)
  find_package(MPI COMPONENTS C QUIET)
  option(WIP_MPI "Split the CLI's long loops over MPI ranks" ${MPI_C_FOUND})
  if(WIP_MPI AND NOT MPI_C_FOUND)
    message(FATAL_ERROR "WIP_MPI is ON but MPI was not found (Debian: libopenmpi-dev openmpi-bin)")
  endif()
  message(STATUS "wip: WIP_MPI ${WIP_MPI}")
  add_subdirectory(analysis)
endif()
if(WIP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(nlohmann_json REQUIRED)
  add_subdirectory(tests)
endif()
if(WIP_PYTHON)
  add_subdirectory(python)
endif()
if(WIP_FUZZ)
  add_subdirectory(fuzz)
endif()
if(WIP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
# The reference documentation, target docs (docs/CMakeLists.txt: Doxygen and Sphinx; WIP_DOCS).
add_subdirectory(docs)
