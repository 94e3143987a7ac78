# libFuzzer targets for the study and robot parsers (scripts/fuzz.sh builds them with clang).
add_executable(study_parser_fuzzer study_parser_fuzzer.cc)
target_link_libraries(study_parser_fuzzer PRIVATE wip::wip)
target_compile_options(study_parser_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(study_parser_fuzzer PRIVATE -fsanitize=fuzzer)
