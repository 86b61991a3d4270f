find_package(benchmark REQUIRED)
add_executable(implab_bench step_bench.cpp)
target_link_libraries(implab_bench PRIVATE implab_core benchmark::benchmark implab_warnings)
