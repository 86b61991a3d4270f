# implab_core: the simulation, Qt-free by construction (it links Eigen, nlohmann-json and Box2D only).

# The built-in scenarios are the JSON files under resources/scenarios, embedded as text.
set(IMPLAB_SCENARIO_NAMES paper paper-no-impedance paper-no-wall circle waypoints-wall)
set(IMPLAB_SCENARIO_ENTRIES "")
set(scenario_files "")
foreach(name IN LISTS IMPLAB_SCENARIO_NAMES)
  set(file ${PROJECT_SOURCE_DIR}/resources/scenarios/${name}.json)
  list(APPEND scenario_files ${file})
  file(READ ${file} text)
  string(APPEND IMPLAB_SCENARIO_ENTRIES "      {\"${name}\", R\"IMPLABJSON(${text})IMPLABJSON\"},\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scenario_files})
configure_file(src/builtin_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp @ONLY)

# The simulation of one scenario: the model, the plants, the run loop and what a scenario's text
# and a run need (its metrics, with the stability module's series stiffness, events and kept-run
# records). The fuzz targets link only these.
set(implab_core_run_sources
  src/analytic_plant.cpp
  src/arm_model.cpp
  src/box2d_plant.cpp
  src/computed_torque.cpp
  src/energy/energy.cpp
  src/environment.cpp
  src/impedance_filter.cpp
  src/inverse_kinematics.cpp
  src/kept/kept_runs.cpp
  src/live/live_policy.cpp
  src/live/live_ramp.cpp
  src/math/reproducible_math.cpp
  src/measure/force_probe.cpp
  src/plant.cpp
  src/plant_factory.cpp
  src/run.cpp
  src/scenario.cpp
  src/scenario_io.cpp
  src/simulator.cpp
  src/stability.cpp
  src/sweep/metrics.cpp
  src/timeline/event.cpp
  src/trajectory.cpp
  src/wall.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
# What is built on runs: the batch engine and sweeps, the live runner and the timeline's history,
# comparisons, measurements, video and the files they write.
set(implab_core_tool_sources
  src/atomic_file.cpp
  src/batch/batch_engine.cpp
  src/batch/lane_kernel.cpp
  src/batch/lane_loader.cpp
  src/batch/lane_metrics.cpp
  src/batch/shared_prefix.cpp
  src/compare/reference_comparison.cpp
  src/compare/reference_curve.cpp
  src/measure/impedance_fit.cpp
  src/measure/impedance_measurement.cpp
  src/measure/measurement_record.cpp
  src/run_log.cpp
  src/sim_runner.cpp
  src/sweep/run_sweep.cpp
  src/sweep/stability_map.cpp
  src/sweep/sweep_csv.cpp
  src/sweep/sweep_job.cpp
  src/sweep/sweep_merge.cpp
  src/sweep/sweep_spec.cpp
  src/timeline/history.cpp
  src/video/ffmpeg_encoder.cpp
  src/video/video_settings.cpp)
# The fuzz build (its own tree, the fuzz preset) compiles, instrumented, only what its targets link.
if(IMPLAB_FUZZ)
  set(implab_core_tool_sources "")
endif()
add_library(implab_core STATIC ${implab_core_run_sources} ${implab_core_tool_sources})
target_include_directories(implab_core PUBLIC include PRIVATE src)
implab_unity_build(implab_core)
# Highway's foreach_target compiles these files once per SIMD target by including them again.
set_source_files_properties(src/batch/lane_kernel.cpp src/batch/lane_metrics.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The batch engine's SIMD kernel (src/batch/lane_kernel.cpp): Highway compiles it once per x86
# target and dispatches at run time (no -march in the shipped binary). It gives the Simulator's
# bits on every target, so no compiler may contract a*b+c into an FMA on its own, in the kernel
# or in the scalar code (GCC's gnu++ default is -ffp-contract=fast, Clang's is on).
target_compile_options(implab_core PRIVATE -ffp-contract=off)
implab_fat_lto_objects(implab_core)  # the tests link its ordinary code, the programs its LTO form
find_package(hwy 1.0 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET GLOBAL sleef>=3.5)
target_compile_features(implab_core PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
target_link_libraries(implab_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE box2d::box2d hwy::hwy PkgConfig::SLEEF implab_warnings)
set_target_properties(implab_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
