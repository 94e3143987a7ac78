add_executable(wip_cli
  main.cc
  common.cc
  commands/simulate.cc
  commands/uneven.cc
  commands/equilibria.cc
  commands/separatrix.cc
  commands/basin.cc
  commands/sweep.cc
  commands/rh.cc
  commands/digital.cc
  commands/map.cc
  commands/tune.cc
  commands/cycle.cc
  commands/continue.cc
  commands/report.cc
  commands/derive.cc
  commands/identify.cc
  commands/margins.cc
)
set_target_properties(wip_cli PROPERTIES OUTPUT_NAME wip)
target_include_directories(wip_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(WIP_SANITIZE)
  target_sources(wip_cli PRIVATE ${PROJECT_SOURCE_DIR}/cmake/lsan_suppressions.cc)
endif()
target_link_libraries(wip_cli PRIVATE wip::front wip::wip fmt::fmt CLI11::CLI11 Threads::Threads)
install(TARGETS wip_cli RUNTIME DESTINATION bin)
if(WIP_MPI)
  # mpirun -n N wip basin|map|sweep|cycle (mpi_session.h); MPI_Init only under a launcher.
  target_sources(wip_cli PRIVATE mpi_session.cc)
  target_compile_definitions(wip_cli PRIVATE WIP_MPI)
  target_link_libraries(wip_cli PRIVATE MPI::MPI_C)
endif()
