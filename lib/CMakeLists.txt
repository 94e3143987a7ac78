add_library(wip
  src/error.cc
  src/params.cc
  src/model.cc
  src/control.cc
  src/invariants.cc
  src/simulate.cc
  src/io.cc
  src/robot_file.cc
  src/classify.cc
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
  src/soft.cc
  src/study.cc
  src/report.cc
)
add_library(wip::wip ALIAS wip)
target_include_directories(wip PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(wip PUBLIC cxx_std_17)
target_compile_definitions(wip PRIVATE WIP_VERSION="${PROJECT_VERSION}")
target_link_libraries(wip
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus Boost::boost Ceres::ceres NLopt::nlopt Threads::Threads)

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
