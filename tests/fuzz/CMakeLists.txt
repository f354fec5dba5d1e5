# libFuzzer targets (clang only; `make fuzz`, docs/cli.md "Fuzzing"). Not part of `make test`.
set(POURPLAN_FUZZ_LOADERS container scene pose tilt model samples plan urdf)
set(_index 0)
foreach(loader IN LISTS POURPLAN_FUZZ_LOADERS)
  add_executable(fuzz_${loader} loaders_fuzz.cc)
  target_compile_definitions(fuzz_${loader} PRIVATE POURPLAN_FUZZ_LOADER=${_index}
                                                    POURPLAN_DATA_DIR="${POURPLAN_DATA_DIR}")
  target_compile_options(fuzz_${loader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${loader} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${loader} PRIVATE pourplan_scene pourplan_identify)
  math(EXPR _index "${_index} + 1")
endforeach()
