cmake_minimum_required(VERSION 3.25)
project(impedance_lab VERSION 0.1.0 DESCRIPTION "Interactive impedance-control simulator" LANGUAGES CXX)

option(IMPLAB_BUILD_UI "Build the Qt 6 desktop program and its widgets" ON)
option(IMPLAB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(IMPLAB_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(IMPLAB_LTO "Link-time optimisation in optimised builds" ON)
option(IMPLAB_BUILD_PYTHON "Build the Python module impedance_lab (when Python 3 and pybind11 are found)" ON)
option(IMPLAB_FUZZ "Build the libFuzzer targets (clang; see the fuzz preset)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Link-time optimisation in optimised builds: the model's 2×2 helpers live in their own files
# (one concept per file) and only inline across files this way; it halves the cost of a step.
include(CheckIPOSupported)
check_ipo_supported(RESULT implab_ipo_ok OUTPUT implab_ipo_msg LANGUAGES CXX)
if(implab_ipo_ok AND IMPLAB_LTO)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON)
endif()
# With GCC the test programs link without LTO (tests/CMakeLists.txt): an LTO link re-optimises the
# whole library for each of some 30 programs, most of a build's time. So the core library carries
# ordinary code beside its LTO form (GCC's fat LTO objects): the programs we ship and the
# benchmarks take the LTO form, the tests the ordinary code, compiled from the same sources with
# the same flags (-ffp-contract=off, no fast-math: the same bits either way). Other compilers keep
# LTO for the tests too.
set(IMPLAB_TESTS_WITHOUT_LTO OFF)
if(implab_ipo_ok AND IMPLAB_LTO AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(IMPLAB_TESTS_WITHOUT_LTO ON)
endif()
function(implab_fat_lto_objects target)
  if(IMPLAB_TESTS_WITHOUT_LTO)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-ffat-lto-objects>)
  endif()
endfunction()

# Unity builds: a target's sources compiled in batches of 8, each batch one compilation, so the
# headers every file includes (Qt, Eigen, GoogleTest, the core's) are parsed and their inline code
# instantiated and optimised once per batch instead of once per file. CI compiles everything four
# times (release, ASan, TSan, fuzz): this is most of its time. Files that cannot share a
# compilation (Highway's per-target re-inclusion) opt out. The debug preset turns it off, so that
# a file missing an include of its own still fails there.
option(IMPLAB_UNITY_BUILD "Compile each target's sources in batches (unity build)" ON)
function(implab_unity_build target)
  if(IMPLAB_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

include(GNUInstallDirs)

# ccache, when installed, in front of the compiler: rebuilds, and CI's core-only build after the
# release build (the same commands for core/ and its tests), take the cached objects.
option(IMPLAB_CCACHE "Compile through ccache when it is installed" ON)
find_program(IMPLAB_CCACHE_PROGRAM ccache)
if(IMPLAB_CCACHE AND IMPLAB_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${IMPLAB_CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(box2d 2.4 REQUIRED)
find_package(CLI11 2.0 REQUIRED)
if(IMPLAB_BUILD_UI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets Charts Svg)
  qt_standard_project_setup()
  # Qt's code generators only on the targets that use Qt (ui/, the GUI, the UI tests), not on the
  # whole project as qt_standard_project_setup sets them: a core or core-test target then compiles
  # with the same command with or without Qt, so the compiler cache below serves both builds.
  set(CMAKE_AUTOMOC OFF)
  set(CMAKE_AUTOUIC OFF)
  # It adds $ORIGIN/../lib to the installed programs' RPATH; we install no library of our own, and
  # a program in /usr/bin finds its libraries where the system keeps them.
  set(CMAKE_INSTALL_RPATH "")
endif()

# Warnings for our own targets only (never global).
add_library(implab_warnings INTERFACE)
target_compile_options(implab_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${IMPLAB_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(core)
if(IMPLAB_BUILD_UI)
  add_subdirectory(ui)
endif()
# The programs need the whole core; the fuzz tree builds only its targets' part (core/CMakeLists.txt).
if(NOT IMPLAB_FUZZ)
  add_subdirectory(app)
endif()
include(cmake/packaging.cmake)

include(CTest)
if(IMPLAB_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(PROJECT_IS_TOP_LEVEL AND BUILD_TESTING)
  add_subdirectory(tests)
endif()
