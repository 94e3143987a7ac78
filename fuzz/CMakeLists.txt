# libFuzzer targets for the study and robot parsers (scripts/fuzz.sh builds them with clang).
# CLN (under GiNaC) keeps static blocks until exit: the suppressions of the sanitizer builds.
add_executable(study_parser_fuzzer study_parser_fuzzer.cc ${PROJECT_SOURCE_DIR}/cmake/lsan_suppressions.cc)
target_link_libraries(study_parser_fuzzer PRIVATE wip::wip)
target_compile_options(study_parser_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(study_parser_fuzzer PRIVATE -fsanitize=fuzzer)
