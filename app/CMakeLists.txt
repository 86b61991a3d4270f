# The release and the commit the programs were built from (`--version`), regenerated at every
# build; used by app/ only.
set(implab_version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/implab_version.h)
add_custom_target(implab_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in -DOUTPUT=${implab_version_header}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${implab_version_header}
  COMMENT "Version header (git describe)"
  VERBATIM)

add_executable(impedance-lab-cli cli_main.cpp cli.cpp cli_sweep.cpp)
target_link_libraries(impedance-lab-cli PRIVATE implab_core CLI11::CLI11 implab_warnings)
implab_unity_build(impedance-lab-cli)
target_include_directories(impedance-lab-cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(impedance-lab-cli implab_version)
install(TARGETS impedance-lab-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(IMPLAB_BUILD_UI)
  # --plot and `figure` draw with the GUI's charts, on the offscreen platform.
  target_compile_definitions(impedance-lab-cli PRIVATE IMPLAB_WITH_UI=1)
  target_link_libraries(impedance-lab-cli PRIVATE implab_ui)

  qt_add_executable(impedance-lab main.cpp)
  set_target_properties(impedance-lab PROPERTIES AUTOMOC ON)
  target_link_libraries(impedance-lab PRIVATE implab_ui implab_warnings)
  target_include_directories(impedance-lab PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  add_dependencies(impedance-lab implab_version)
  # The window's icon, also when the program runs from the build tree (no icon theme installed).
  qt_add_resources(impedance-lab app_icon
    PREFIX /icons
    BASE ${PROJECT_SOURCE_DIR}/resources/icons
    FILES ${PROJECT_SOURCE_DIR}/resources/icons/io.github.impedancelab.ImpedanceLab.svg)
  install(TARGETS impedance-lab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The Python module, a front end like the CLI (app/python).
if(IMPLAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
