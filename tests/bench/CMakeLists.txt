# Measured as the programs ship: with the LTO that tests/CMakeLists.txt turns off for the tests.
if(IMPLAB_TESTS_WITHOUT_LTO)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON)
  set_property(DIRECTORY PROPERTY LINK_OPTIONS "")  # not the tests' -fno-lto
endif()
find_package(benchmark REQUIRED)
add_executable(implab_bench step_bench.cpp step_floor_bench.cpp)
target_link_libraries(implab_bench PRIVATE implab_core benchmark::benchmark implab_warnings)
add_executable(implab_batch_bench batch_bench.cpp)
target_link_libraries(implab_batch_bench PRIVATE implab_core benchmark::benchmark implab_warnings)
