# libFuzzer targets (the fuzz preset: clang with -fsanitize=fuzzer-no-link,address,undefined for
# everything, -fsanitize=fuzzer for these two). Seed corpora under corpus/.
foreach(target fuzz_scenario fuzz_override)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE implab_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
