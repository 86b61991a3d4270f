add_executable(impedance-lab-cli cli_main.cpp cli.cpp cli_sweep.cpp)
target_compile_definitions(impedance-lab-cli PRIVATE IMPLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(impedance-lab-cli PRIVATE implab_core CLI11::CLI11 implab_warnings)
if(IMPLAB_BUILD_UI)
  # --plot and `figure` draw with the GUI's charts, on the offscreen platform.
  target_compile_definitions(impedance-lab-cli PRIVATE IMPLAB_WITH_UI=1)
  target_link_libraries(impedance-lab-cli PRIVATE implab_ui)

  qt_add_executable(impedance-lab main.cpp)
  target_link_libraries(impedance-lab PRIVATE implab_ui implab_warnings)
endif()

# The Python module, a front end like the CLI (app/python).
if(IMPLAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
