find_package(GTest REQUIRED)
include(GoogleTest)

# The test programs link without LTO where the libraries carry ordinary code for them
# (IMPLAB_TESTS_WITHOUT_LTO, top CMakeLists.txt). -fno-lto must be said: GCC's linker plugin
# otherwise runs LTO on any object with an LTO form, -flto or not. (The benchmarks, in bench/, set
# both back: they measure the programs' speed.)
if(IMPLAB_TESTS_WITHOUT_LTO)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE OFF)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO OFF)
  add_link_options($<$<CONFIG:Release,RelWithDebInfo>:-fno-lto>)
endif()

# The core test programs all parse GoogleTest, Eigen and the core's own headers. Those are
# compiled once, into a precompiled header that every core test program reuses (REUSE_FROM an
# OBJECT library: CMake 3.25 cannot reuse one from an executable). Measured side by side (Qt-free,
# no ccache) it took their build from 174 s to 158 s. ccache caches compilations through it only
# with its pch_defines and time_macros sloppiness, and shares them between build folders only with
# a base folder (.ci/run sets both); without, it compiles them, uncached.
add_library(implab_core_test_pch OBJECT support/core_test_pch.cpp)
target_link_libraries(implab_core_test_pch PRIVATE implab_core GTest::gtest implab_warnings)
target_include_directories(implab_core_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_precompile_headers(implab_core_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core> <cmath>
  <string> <vector> <algorithm> "${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.h")

# One test program per unit, mirroring core/src; gtest_discover_tests registers each TEST with CTest.
function(implab_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE implab_core GTest::gtest GTest::gtest_main implab_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_precompile_headers(${name} REUSE_FROM implab_core_test_pch)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endfunction()

implab_add_test(arm_model_test core/arm_model_test.cpp)
implab_add_test(reproducible_math_test core/reproducible_math_test.cpp)
implab_add_test(inverse_kinematics_test core/inverse_kinematics_test.cpp)
implab_add_test(wall_test core/wall_test.cpp)
implab_add_test(trajectory_test core/trajectory_test.cpp)
implab_add_test(impedance_filter_test core/impedance_filter_test.cpp)
implab_add_test(computed_torque_test core/computed_torque_test.cpp)
implab_add_test(scenario_test core/scenario_test.cpp)
implab_add_test(simulator_test core/simulator_test.cpp)
implab_add_test(first_steps_test core/first_steps_test.cpp)
implab_add_test(box2d_plant_test core/box2d_plant_test.cpp)
implab_add_test(sim_runner_test core/sim_runner_test.cpp)
implab_add_test(event_test core/event_test.cpp)
implab_add_test(kept_runs_test core/kept_runs_test.cpp)
implab_add_test(history_test core/history_test.cpp)
implab_add_test(live_policy_test core/live_policy_test.cpp)
implab_add_test(stability_test core/stability_test.cpp)
implab_add_test(energy_test core/energy_test.cpp)
implab_add_test(run_log_test core/run_log_test.cpp)
implab_add_test(reference_comparison_test core/reference_comparison_test.cpp)
implab_add_test(impedance_measurement_test core/impedance_measurement_test.cpp)
implab_add_test(atomic_file_test core/atomic_file_test.cpp)
implab_add_test(stability_map_test core/stability_map_test.cpp)
implab_add_test(batch_engine_test core/batch_engine_test.cpp)
implab_add_test(shared_prefix_test core/shared_prefix_test.cpp)
target_include_directories(shared_prefix_test PRIVATE ${PROJECT_SOURCE_DIR}/core/src)  # internal
implab_add_test(metrics_test core/metrics_test.cpp)
implab_add_test(sweep_test core/sweep_test.cpp)
implab_add_test(video_settings_test core/video_settings_test.cpp)
implab_add_test(numerical_faults_test reliability/numerical_faults_test.cpp)
implab_add_test(file_failure_test reliability/file_failure_test.cpp)
implab_add_test(stress_test reliability/stress_test.cpp)

# The CLI, run as a user would run it.
add_executable(cli_test app/cli_test.cpp)
target_link_libraries(cli_test PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json implab_warnings)
target_include_directories(cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_features(cli_test PRIVATE cxx_std_20)
target_compile_definitions(cli_test PRIVATE IMPLAB_CLI="$<TARGET_FILE:impedance-lab-cli>"
  IMPLAB_PROJECT_VERSION="${PROJECT_VERSION}" IMPLAB_README="${PROJECT_SOURCE_DIR}/README.md")
add_dependencies(cli_test impedance-lab-cli)
if(IMPLAB_BUILD_UI)
  target_compile_definitions(cli_test PRIVATE IMPLAB_CLI_DRAWS=1)  # --plot and `figure` exist
endif()
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)

# The widgets, on the offscreen platform.
if(IMPLAB_BUILD_UI)
  # `run --video` draws with the widgets: the Qt build only.
  add_executable(video_test app/video_test.cpp)
  target_link_libraries(video_test PRIVATE GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json implab_warnings)
  target_include_directories(video_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_features(video_test PRIVATE cxx_std_20)
  target_compile_definitions(video_test PRIVATE IMPLAB_CLI="$<TARGET_FILE:impedance-lab-cli>")
  add_dependencies(video_test impedance-lab-cli)
  gtest_discover_tests(video_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)

  find_package(Qt6 REQUIRED COMPONENTS Test)
  add_executable(ui_test ui/ui_test_main.cpp ui/main_window_test.cpp ui/long_run_test.cpp
    ui/export_test.cpp ui/sweep_panel_test.cpp ui/video_export_test.cpp
    ui/frame_renderer_test.cpp ui/timeline_test.cpp ui/kept_runs_test.cpp ui/undo_test.cpp
    ui/reference_test.cpp ui/energy_plot_test.cpp ui/measure_dialog_test.cpp
    ui/live_policy_panel_test.cpp ui/plot_buffers_test.cpp ui/labeled_slider_test.cpp
    ui/plot_panel_test.cpp ui/zoom_chart_view_test.cpp ui/arm_view_test.cpp)
  target_link_libraries(ui_test PRIVATE implab_ui Qt6::Test GTest::gtest implab_warnings)
  set_target_properties(ui_test PROPERTIES AUTOMOC ON)
  implab_unity_build(ui_test)
  target_precompile_headers(ui_test PRIVATE <gtest/gtest.h> <QTest> ${IMPLAB_UI_COMMON_HEADERS})
  target_include_directories(ui_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(ui_test PRIVATE IMPLAB_CLI="$<TARGET_FILE:impedance-lab-cli>")
  add_dependencies(ui_test impedance-lab-cli)
  gtest_discover_tests(ui_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ui ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endif()

# The Python module (app/python), run by pytest with Debian's python3 and compared with the CLI.
if(TARGET _impedance_lab)
  execute_process(COMMAND ${IMPLAB_PYTHON_EXECUTABLE} -c "import pytest"
    RESULT_VARIABLE implab_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(implab_no_pytest)
    message(STATUS "Python tests: not registered (${IMPLAB_PYTHON_EXECUTABLE} has no pytest: "
                   "install python3-pytest)")
  else()
    set(implab_python_env
      "PYTHONPATH=${IMPLAB_PYTHONPATH}"
      "IMPLAB_CLI=$<TARGET_FILE:impedance-lab-cli>"
      "PYTHONDONTWRITEBYTECODE=1"
      "MPLBACKEND=Agg")
    foreach(suite IN ITEMS scenario run sweep dask example)
      add_test(NAME python_${suite}
        COMMAND ${IMPLAB_PYTHON_EXECUTABLE} -m pytest -p no:cacheprovider -q
                ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
      set_tests_properties(python_${suite} PROPERTIES LABELS python
        ENVIRONMENT "${implab_python_env}")
    endforeach()
  endif()
endif()

if(IMPLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
