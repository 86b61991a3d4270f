# Writes the header that tells `--version` which release and which commit a program was built
# from. Run as a script at every build (app/CMakeLists.txt), so a commit made after configuring
# still shows; configure_file rewrites the header only when its text changes, so an unchanged
# commit recompiles nothing.
#   cmake -DSOURCE_DIR=... -DINPUT=version.h.in -DOUTPUT=.../implab_version.h -DVERSION=0.1.0 -P write_version.cmake
set(IMPLAB_GIT_COMMIT "unknown")  # outside a git checkout (a source tarball), or without git
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(
    COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty
    RESULT_VARIABLE rc
    OUTPUT_VARIABLE out
    OUTPUT_STRIP_TRAILING_WHITESPACE
    ERROR_QUIET)
  if(rc EQUAL 0 AND NOT out STREQUAL "")
    set(IMPLAB_GIT_COMMIT "${out}")
  endif()
endif()
set(IMPLAB_VERSION "${VERSION}")
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
