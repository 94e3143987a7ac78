add_library(wip
  src/version.cc
  src/error.cc
  src/limits.cc
  src/parse.cc
  src/params.cc
  src/parameter.cc
  src/model.cc
  src/model_choice.cc
  src/control.cc
  src/invariants.cc
  src/simulate.cc
  src/io.cc
  src/robot_file.cc
  src/si.cc
  src/classify.cc
  src/certify.cc
  src/cleanup.cc
  src/claims.cc
  src/equilibria.cc
  src/separatrix.cc
  src/parallel.cc
  src/basin.cc
  src/sweep.cc
  src/uneven.cc
  src/linearize.cc
  src/routh_hurwitz.cc
  src/stability_map.cc
  src/tuning.cc
  src/identify/log.cc
  src/identify/fit.cc
  src/identify/shooting.cc
  src/identify/constrained.cc
  src/identify/statistics.cc
  src/identify/work.cc
  src/ensemble/simd.cc
  src/soft/model.cc
  src/soft/integrators.cc
  src/soft/equilibria.cc
  src/soft/cycle.cc
  src/continuation/engine.cc
  src/continuation/normal_form.cc
  src/continuation/continuation.cc
  src/continuation/cycles.cc
  src/continuation/stick_slip.cc
  src/continuation/stick_slip_map.cc
  src/continuation/table.cc
  src/study.cc
  src/toml_reader.cc
  src/report/sections/robot.cc
  src/report/sections/robot_identify.cc
  src/report/sections/robot_soft.cc
  src/report/sections/model.cc
  src/report/sections/flat.cc
  src/report/sections/incline.cc
  src/report/sections/pid.cc
  src/report/sections/soft.cc
  src/report/sections/compared.cc
  src/report/sections/tuning.cc
  src/report/sections/continuation.cc
  src/report/sections/errata.cc
  src/report/sections/claims.cc
  src/report/shared.cc
  src/report/derivation_latex.cc
  src/report/text_template.cc
  src/report/files.cc
  src/report/pdflatex.cc
  src/report/report.cc
  src/symbolic/symbols.cc
  src/symbolic/printer.cc
  src/symbolic/lagrange.cc
  src/symbolic/derive.cc
  src/symbolic/paper_checker.cc
  src/symbolic/entries.cc
  ${CMAKE_CURRENT_BINARY_DIR}/paper_equations_data.cc
  ${CMAKE_CURRENT_BINARY_DIR}/report_templates_data.cc
)
# The paper's printed equations (lib/data/paper_equations.toml) are compiled into the library, so
# `wip derive --check-paper` needs no file at run time; editing the data file re-runs CMake.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/paper_equations.toml WIP_PAPER_EQUATIONS)
configure_file(src/paper_equations_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/paper_equations_data.cc
  @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS data/paper_equations.toml)
# The report's LaTeX templates (reports/templates/*.tex, text_template.h) are compiled in the same
# way: nothing is read from the source tree at run time.
set(WIP_REPORT_TEMPLATE_FILES document model flat incline pid soft physical tuning continuation
    errata claims derivation robot)
set(WIP_REPORT_TEMPLATES "")
foreach(name IN LISTS WIP_REPORT_TEMPLATE_FILES)
  set(template ${PROJECT_SOURCE_DIR}/reports/templates/${name}.tex)
  file(READ ${template} text)
  string(APPEND WIP_REPORT_TEMPLATES "    {\"${name}\", R\"wiptex(${text})wiptex\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${template})
endforeach()
configure_file(src/report/templates_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/report_templates_data.cc
  @ONLY)
add_library(wip::wip ALIAS wip)
# The Python module (python/) links this static library into a shared object.
if(WIP_PYTHON)
  set_target_properties(wip PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
target_include_directories(wip PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# lib/src: the private headers (Highway's foreach_target re-includes ensemble/simd.cc by this path).
target_include_directories(wip PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(wip PUBLIC cxx_std_17)
target_compile_definitions(wip PRIVATE WIP_VERSION="${PROJECT_VERSION}")
# No public header includes Eigen, Ceres, Boost.Odeint, NLopt or GiNaC: they are private.
target_link_libraries(wip
  PRIVATE Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus Boost::boost Ceres::ceres NLopt::nlopt Threads::Threads
          PkgConfig::GINAC hwy::hwy)
# The ensemble engine is compiled once per instruction set (Highway's foreach_target) and keeps
# a * b + c as two roundings on each, so that a lane takes the steps the scalar engine takes; the
# note is GCC's remark that a vector argument's ABI changed in GCC 4.6 (all callers are inlined).
# Under the sanitizers nothing is flattened, and GCC 12 cannot pass another instruction set's
# vectors through the generic (uninstrumented-target) Odeint templates (an internal compiler error):
# that build has the baseline target only.
# -falign-functions=64: the engine's hot loops sit at the same offsets whatever the link puts before
# them (measured on W1, AVX-512: 270-280 ms or 165-210 ms by the link's layout at 16-byte alignment).
set(WIP_SIMD_OPTIONS -ffp-contract=off -Wno-psabi -falign-functions=64)
if(WIP_SANITIZE)
  list(APPEND WIP_SIMD_OPTIONS -DHWY_COMPILE_ONLY_STATIC=1)
endif()
set_source_files_properties(src/ensemble/simd.cc PROPERTIES COMPILE_OPTIONS "${WIP_SIMD_OPTIONS}")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS wip EXPORT wipTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/wip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT wipTargets NAMESPACE wip:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wip)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wipConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wipConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wip)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wipConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wipConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/wipConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wip)
