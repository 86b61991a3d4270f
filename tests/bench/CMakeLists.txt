# Measured as the programs ship: with LTO where the build has it (tests/CMakeLists.txt turns it off).
if(implab_ipo_ok AND IMPLAB_LTO)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON)
endif()
set_property(DIRECTORY PROPERTY LINK_OPTIONS "")  # not the tests' -fno-lto
find_package(benchmark REQUIRED)
add_executable(implab_bench step_bench.cpp)
target_link_libraries(implab_bench PRIVATE implab_core benchmark::benchmark implab_warnings)
add_executable(implab_batch_bench batch_bench.cpp)
target_link_libraries(implab_batch_bench PRIVATE implab_core benchmark::benchmark implab_warnings)
