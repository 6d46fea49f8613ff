# The case-reader fuzzer (scripts/fuzz): clang's libFuzzer, with ASan and UBSan, over gannet_cases
# built with coverage instrumentation (GANNET_FUZZ in the root CMakeLists.txt).
add_executable(fuzz_case_reader fuzz_case_reader.cpp)
target_link_libraries(fuzz_case_reader PRIVATE gannet_cases gannet_warnings)
target_link_options(fuzz_case_reader PRIVATE -fsanitize=fuzzer)
