find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per unit, mirroring core/src; gtest_discover_tests registers each TEST with CTest.
function(implab_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE implab_core GTest::gtest GTest::gtest_main implab_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endfunction()

implab_add_test(arm_model_test core/arm_model_test.cpp)
