include(GoogleTest)

add_library(wip_test_utilities INTERFACE)
target_include_directories(wip_test_utilities INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wip_test_utilities INTERFACE wip::wip GTest::gtest_main GTest::gmock
                      Ceres::ceres fmt::fmt Boost::boost nlohmann_json::nlohmann_json)
if(WIP_SANITIZE)
  target_sources(wip_test_utilities INTERFACE ${PROJECT_SOURCE_DIR}/cmake/lsan_suppressions.cc)
endif()

# One test program per header (STYLE.md practice 13).
set(WIP_TESTS
  params_test
  si_test
  limits_test
  model_test
  dynamics_test
  invariants_test
  simulate_test
  simulation_test
  io_test
  certify_test
  claims_test
  enum_names_test
  equilibria_test
  separatrix_test
  basin_test
  ensemble_test
  ensemble_sampled_test
  identify_test
  sweep_test
  uneven_test
  routh_hurwitz_test
  digital_test
  margins_test
  parallel_test
  stability_map_test
  tuning_test
  soft_test
  report_test
  robot_report_test
  text_template_test
  study_results_test
  symbolic_test
  continuation_test
  stick_slip_continuation_test
  field_mention_test
  hybrid_test
  digital_map_test
  report_digital_test
  motor_test
)
foreach(t IN LISTS WIP_TESTS)
  add_executable(${t} ${t}.cc)
  target_link_libraries(${t} PRIVATE wip_test_utilities)
  target_compile_definitions(${t} PRIVATE WIP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                             WIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

add_executable(report_pdf_test report_pdf_test.cc)
target_link_libraries(report_pdf_test PRIVATE wip_test_utilities)
gtest_discover_tests(report_pdf_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS slow)

if(TARGET wip_cli)
  # The command line's contract, one program a group of subcommands (each under the size rule):
  # issue 27's hybrid loop on simulate, the digital parameters of map and sweep and the motor,
  # issue 28's wip margins among them.
  foreach(t cli_test cli_commands_test cli_identify_si_test cli_digital_test cli_hybrid_test
          cli_margins_test cli_digital_map_test cli_motor_test)
    add_executable(${t} ${t}.cc)
    target_link_libraries(${t} PRIVATE wip_test_utilities nlohmann_json::nlohmann_json)
    target_compile_definitions(${t} PRIVATE WIP_CLI_PATH="$<TARGET_FILE:wip_cli>"
                               WIP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
    add_dependencies(${t} wip_cli)
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()

  # Issue 30's `wip identify` failures, one regression test each (the CLI's side).
  add_executable(identify_cli_test identify_cli_test.cc)
  target_link_libraries(identify_cli_test PRIVATE wip_test_utilities nlohmann_json::nlohmann_json)
  target_compile_definitions(identify_cli_test PRIVATE WIP_CLI_PATH="$<TARGET_FILE:wip_cli>"
                             WIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(identify_cli_test wip_cli)
  gtest_discover_tests(identify_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  # Issue 12's contract on seeded bad input (3400 cases; 300 under the sanitizers, which are slower).
  add_executable(fuzz_test fuzz_test.cc)
  target_link_libraries(fuzz_test PRIVATE wip_test_utilities)
  target_compile_definitions(fuzz_test PRIVATE WIP_CLI_PATH="$<TARGET_FILE:wip_cli>"
                             WIP_FUZZ_CASES=$<IF:$<BOOL:${WIP_SANITIZE}>,300,3400>)
  add_dependencies(fuzz_test wip_cli)
  gtest_discover_tests(fuzz_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS fuzz)

  # Issue 12's listed failures, one regression case each.
  foreach(t reliability_test reliability_outputs_test)
    add_executable(${t} ${t}.cc)
    target_link_libraries(${t} PRIVATE wip_test_utilities)
    target_compile_definitions(${t} PRIVATE WIP_CLI_PATH="$<TARGET_FILE:wip_cli>")
    add_dependencies(${t} wip_cli)
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()

  # The executable run twice in separate processes: byte-identical files (issue 11). Label rerun:
  # each test is the same code path run twice (the report, derive --all), which the other tests
  # run once, so the sanitizer pass leaves them out (scripts/test.sh; 228 s of its CPU time).
  add_executable(reproducible_test reproducible_test.cc)
  target_link_libraries(reproducible_test PRIVATE wip_test_utilities)
  target_compile_definitions(reproducible_test PRIVATE WIP_CLI_PATH="$<TARGET_FILE:wip_cli>")
  add_dependencies(reproducible_test wip_cli)
  gtest_discover_tests(reproducible_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS rerun)
endif()

# Packaging tested like code: install, find_package(wip) from a separate project, run it.
add_test(NAME PackageConsumer.FindPackageBuildsAndRuns
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/package)
set_tests_properties(PackageConsumer.FindPackageBuildsAndRuns PROPERTIES LABELS slow TIMEOUT 600)

# `mpirun -n 1|2|3 wip basin|map|sweep|cycle` against the plain run (issue 14 item 4). Label mpi:
# the sanitizer pass skips it (LeakSanitizer reports Open MPI's own allocations).
if(TARGET wip_cli AND WIP_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(mpi_test mpi_test.cc)
  target_link_libraries(mpi_test PRIVATE wip_test_utilities)
  target_compile_definitions(mpi_test PRIVATE WIP_CLI_PATH="$<TARGET_FILE:wip_cli>"
                             WIP_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_test wip_cli)
  # The test sets OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 for its mpirun (CI
  # runs as root, which Open MPI refuses otherwise).
  gtest_discover_tests(mpi_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS mpi)
endif()
