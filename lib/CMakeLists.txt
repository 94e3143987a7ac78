# The library in layers (issue 26 item 6): each layer a static library of its own that links only
# what its sources use, so that a consumer pays only for the layers it links (the package consumer,
# tests/package, links the core alone) and a wrong-way include fails to build. Each layer compiles
# against a view of lib/include/wip that holds only its own headers and those of the layers it
# links (symbolic links under the build tree, made by wip_layer below): a core source that
# includes "wip/tuning.h" finds no such file. Each layer's archive is also linked whole into an
# empty program (wip_<layer>_links): an object that calls a layer above, or a library its layer
# does not link (Ceres' solver from the core), is an undefined reference there.
#
#   core      base (errors, limits, parsing, files, threads), roots and their     Eigen, Boost, fmt,
#             certificates, the physics (parameters, model, control, dynamics,    Threads; Ceres' Jets
#             invariants, SI units, linearisation, equilibria, uneven ground,     (ceres/jet.h, header
#             soft ground's law) and the integration (simulate, soft_simulate,    only, nothing linked)
#             and simulation, which chooses between them by the ground)
#   analysis  folds, separatrix, basins and the SIMD ensemble, sweeps, stability   core, Ceres (folds),
#             maps, Routh-Hurwitz, continuation, soft ground's equilibria and     Highway (ensemble)
#             cycle
#   files     the robot file (TOML) and the model it chooses                      core, toml++
#   identify  identification from logs (identify/)                               core, Ceres
#   tuning    gain tuning                                                         analysis, NLopt
#   symbolic  the derivation, its proofs and the paper check (symbolic/)          core, GiNaC, toml++,
#                                                                                 Ceres' Jets (header)
#   report    the study, its results, the claims and the report (report/)         all of the above
#   wip       all of them: what the CLI, the Python module and the tests link (INTERFACE)
#
# Soft ground is split by floor (issue 26 item 3): its law (soft.h, soft/model.cc) and integrators
# (soft_simulate.h, soft/options.cc and soft/integrators.cc) are in the core, its analyses (the
# equilibria, soft_equilibria.h, and the stick-slip cycle, soft_cycle.h) in the analysis layer.

# The Python module (python/) links these static libraries into a shared object.
if(WIP_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

set(WIP_LAYER_VIEWS ${CMAKE_CURRENT_BINARY_DIR}/layers)
set(WIP_LAYER_HEADERS "")
# wip_layer(NAME HEADERS h... SOURCES s... LINKS layer...): the static library wip_NAME (wip::NAME,
# exported as NAME), its view of the headers, and the layers it links (PUBLIC: its headers include
# theirs). Third-party libraries are linked by the caller, PRIVATE: no public header includes them.
function(wip_layer name)
  cmake_parse_arguments(L "" "" "HEADERS;SOURCES;LINKS" ${ARGN})
  add_library(wip_${name} STATIC ${L_SOURCES})
  add_library(wip::${name} ALIAS wip_${name})
  set_target_properties(wip_${name} PROPERTIES EXPORT_NAME ${name})
  set(view ${WIP_LAYER_VIEWS}/${name})
  file(REMOVE_RECURSE ${view})
  file(MAKE_DIRECTORY ${view}/wip)
  foreach(h IN LISTS L_HEADERS)
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/wip/${h} ${view}/wip/${h} SYMBOLIC)
  endforeach()
  target_include_directories(wip_${name} PUBLIC $<BUILD_INTERFACE:${view}>
                             $<INSTALL_INTERFACE:include>)
  # lib/src: the private headers (Highway's foreach_target re-includes ensemble/simd.cc by this
  # path). They are fenced by the link check only: a private header is included by its path.
  target_include_directories(wip_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(wip_${name} PUBLIC cxx_std_17)
  foreach(below IN LISTS L_LINKS)
    target_link_libraries(wip_${name} PUBLIC wip_${below})
  endforeach()
  set(WIP_LAYER_HEADERS ${WIP_LAYER_HEADERS} ${L_HEADERS} PARENT_SCOPE)
  # The whole archive in an empty program: an undefined reference is a wrong-way call.
  if(WIP_IS_TOP_LEVEL AND CMAKE_VERSION VERSION_GREATER_EQUAL 3.24)
    add_executable(wip_${name}_links ${CMAKE_CURRENT_SOURCE_DIR}/src/layer_links.cc)
    target_link_libraries(wip_${name}_links PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,wip_${name}>")
  endif()
endfunction()

# The paper's printed equations (lib/data/paper_equations.toml) are compiled into the library, so
# `wip derive --check-paper` needs no file at run time; editing the data file re-runs CMake.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/paper_equations.toml WIP_PAPER_EQUATIONS)
configure_file(src/paper_equations_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/paper_equations_data.cc
  @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS data/paper_equations.toml)
# The report's LaTeX templates (reports/templates/*.tex, text_template.h) are compiled in the same
# way: nothing is read from the source tree at run time.
set(WIP_REPORT_TEMPLATE_FILES document model flat incline pid soft physical tuning continuation
    errata claims derivation robot digital)
set(WIP_REPORT_TEMPLATES "")
foreach(name IN LISTS WIP_REPORT_TEMPLATE_FILES)
  set(template ${PROJECT_SOURCE_DIR}/reports/templates/${name}.tex)
  file(READ ${template} text)
  string(APPEND WIP_REPORT_TEMPLATES "    {\"${name}\", R\"wiptex(${text})wiptex\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${template})
endforeach()
configure_file(src/report/templates_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/report_templates_data.cc
  @ONLY)
wip_layer(core
  HEADERS
    error.h field_mention.h limits.h parse.h enum_names.h io.h cleanup.h parallel.h
    enclosure.h certify.h version.h
    params.h parameter.h model.h control.h motor.h second_order.h dynamics.h invariants.h si.h
    classify.h linearize.h equilibria.h uneven.h soft.h
    simulate.h soft_simulate.h simulation.h digital_controller.h
  SOURCES
    # base
    src/version.cc
    src/error.cc
    src/limits.cc
    src/parse.cc
    src/io.cc
    src/cleanup.cc
    src/parallel.cc
    # roots (roots.h, private) and their certificates
    src/certify.cc
    # physics
    src/params.cc
    src/parameter.cc
    src/model.cc
    src/control.cc
    src/motor.cc
    src/invariants.cc
    src/si.cc
    src/classify.cc
    src/linearize.cc
    src/equilibria.cc
    src/uneven.cc
    src/soft/model.cc
    src/digital_controller.cc
    # integration (integrate/, private)
    src/simulate.cc
    src/soft/options.cc
    src/soft/integrators.cc
    src/simulation.cc
)
# Ceres' include directory for ceres/jet.h alone (header only, on Eigen): the core links no Ceres.
target_include_directories(wip_core SYSTEM PRIVATE
  $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
set_source_files_properties(src/version.cc PROPERTIES COMPILE_DEFINITIONS WIP_VERSION="${PROJECT_VERSION}")
target_link_libraries(wip_core PRIVATE Eigen3::Eigen Boost::boost fmt::fmt Threads::Threads)

wip_layer(analysis
  HEADERS
    folds.h separatrix.h ensemble.h basin.h sweep.h stability_map.h routh_hurwitz.h continuation.h
    soft_equilibria.h soft_cycle.h digital.h margins.h digital_parameter.h
  SOURCES
    # soft ground's analyses (soft/, on the core's law and integrators)
    src/soft/equilibria.cc
    src/soft/cycle.cc
    src/folds.cc
    src/separatrix.cc
    src/ensemble/simd.cc
    src/basin.cc
    src/sweep.cc
    src/routh_hurwitz.cc
    src/stability_map.cc
    # digital/: the sampled, delayed loop (private digital_internal.h; loop.cc alone includes
    # Eigen's MatrixFunctions)
    src/digital/controller.cc
    src/digital/loop.cc
    src/digital/jury.cc
    src/digital/margins.cc
    # the loop broken at the torque (margins.h; private polynomial_internal.h)
    src/digital/open_loop.cc
    src/digital/loop_margins.cc
    src/digital/parameter.cc
    # continuation/ (private continuation_internal.h)
    src/continuation/engine.cc
    src/continuation/normal_form.cc
    src/continuation/continuation.cc
    src/continuation/cycles.cc
    src/continuation/stick_slip.cc
    src/continuation/stick_slip_map.cc
    src/continuation/table.cc
  LINKS core
)
target_link_libraries(wip_analysis PRIVATE Eigen3::Eigen Boost::boost fmt::fmt Threads::Threads
                      Ceres::ceres hwy::hwy)

wip_layer(files
  HEADERS robot_file.h model_choice.h
  SOURCES
    src/toml_reader.cc
    src/robot_file.cc
    src/model_choice.cc
  LINKS core
)
target_link_libraries(wip_files PRIVATE fmt::fmt tomlplusplus::tomlplusplus)

# identify/: every source of identification goes here (its private identify_internal.h).
wip_layer(identify
  HEADERS identify.h
  SOURCES
    src/identify/log.cc
    src/identify/fit.cc
    src/identify/shooting.cc
    src/identify/constrained.cc
    src/identify/statistics.cc
    src/identify/work.cc
  LINKS core
)
target_link_libraries(wip_identify PRIVATE Eigen3::Eigen Boost::boost fmt::fmt Threads::Threads
                      Ceres::ceres)

wip_layer(tuning
  HEADERS tuning.h
  SOURCES src/tuning.cc
  LINKS analysis
)
target_link_libraries(wip_tuning PRIVATE fmt::fmt NLopt::nlopt)

wip_layer(symbolic
  HEADERS symbolic.h
  SOURCES
    src/symbolic/symbols.cc
    src/symbolic/printer.cc
    src/symbolic/lagrange.cc
    src/symbolic/derive.cc
    src/symbolic/stick.cc
    src/symbolic/motor.cc
    src/symbolic/paper_checker.cc
    src/symbolic/entries.cc
    ${CMAKE_CURRENT_BINARY_DIR}/paper_equations_data.cc
  LINKS core
)
# GiNaC (Debian libginac-dev) only here. Ceres' Jets (header only, on Eigen) for the stick friction's
# rate as the integrators instantiate it (symbolic/stick.cc); nothing of Ceres is linked.
target_link_libraries(wip_symbolic PRIVATE fmt::fmt tomlplusplus::tomlplusplus PkgConfig::GINAC
                      Eigen3::Eigen)
target_include_directories(wip_symbolic SYSTEM PRIVATE
  $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)

wip_layer(report
  HEADERS study.h study_results.h claims.h text_template.h report.h
  SOURCES
    src/study.cc
    src/claims.cc
    # report/: one file a section (sections/), the loop over them and what they share
    src/report/sections/robot.cc
    src/report/sections/robot_identify.cc
    src/report/sections/robot_soft.cc
    src/report/sections/model.cc
    src/report/sections/flat.cc
    src/report/sections/incline.cc
    src/report/sections/pid.cc
    src/report/sections/digital.cc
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
    ${CMAKE_CURRENT_BINARY_DIR}/report_templates_data.cc
  LINKS analysis files identify tuning symbolic
)
target_link_libraries(wip_report PRIVATE Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus
                      Threads::Threads)

# Every public header belongs to one layer: a new header is placed in the list of its layer.
file(GLOB WIP_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/include/wip
     ${CMAKE_CURRENT_SOURCE_DIR}/include/wip/*.h)
foreach(h IN LISTS WIP_PUBLIC_HEADERS)
  list(FIND WIP_LAYER_HEADERS ${h} at)
  if(at EQUAL -1)
    message(FATAL_ERROR "lib/include/wip/${h} is in no layer: add it to the HEADERS of one "
                        "wip_layer() in lib/CMakeLists.txt")
  endif()
endforeach()
set(WIP_LAYER_HEADERS_ONCE ${WIP_LAYER_HEADERS})
list(REMOVE_DUPLICATES WIP_LAYER_HEADERS_ONCE)
if(NOT WIP_LAYER_HEADERS_ONCE STREQUAL WIP_LAYER_HEADERS)
  message(FATAL_ERROR "lib/CMakeLists.txt: a header is in the HEADERS of two layers")
endif()

# wip (wip::wip): every layer, what the CLI, the Python module, the tests and a consumer that wants
# the whole library link. Its headers are lib/include itself, and it links the layers LINK_ONLY (no
# layer's view of the headers reaches its users), so the programs compile as before.
add_library(wip INTERFACE)
add_library(wip::wip ALIAS wip)
target_include_directories(wip INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(wip INTERFACE cxx_std_17)
set(WIP_LAYERS core analysis files identify tuning symbolic report)
foreach(layer IN LISTS WIP_LAYERS)
  target_link_libraries(wip INTERFACE "$<LINK_ONLY:wip_${layer}>")
endforeach()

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
# One export set a layer, so that find_package(wip COMPONENTS core) reads the core's targets alone
# and finds the core's dependencies alone (cmake/wipConfig.cmake.in); wip::wip is its own set.
foreach(layer IN LISTS WIP_LAYERS)
  install(TARGETS wip_${layer} EXPORT wip-${layer}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT wip-${layer}-targets NAMESPACE wip:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wip)
endforeach()
install(TARGETS wip EXPORT wip-wip-targets)
install(EXPORT wip-wip-targets NAMESPACE wip:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wip)
install(DIRECTORY include/wip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wipConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wipConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wip)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wipConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wipConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/wipConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wip)
