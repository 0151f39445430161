# hil-fuzz: libFuzzer on what a peer's bytes go through before anything reaches the
# physics; hil-fuzz-seeds writes its seed corpus (valid messages of every kind).
add_executable(hil-fuzz decode_and_validate.cpp)
target_link_libraries(hil-fuzz PRIVATE hil_common hil_warnings)
target_link_options(hil-fuzz PRIVATE -fsanitize=fuzzer)
add_executable(hil-fuzz-seeds write_seeds.cpp)
target_link_libraries(hil-fuzz-seeds PRIVATE hil_common hil_warnings)
