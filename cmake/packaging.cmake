# Installing Impedance Lab as a program, and its Debian package (CPack's DEB generator).
#   cmake --install build/release --prefix /usr/local        installs it
#   cpack --preset release                                  build/release/impedance-lab_<version>_amd64.deb
# The executables' rules are in app/CMakeLists.txt. The built-in scenarios are compiled into the
# core library (core/CMakeLists.txt), so no scenario file is installed: nothing reads them from disk.

set(IMPLAB_APP_ID io.github.impedancelab.ImpedanceLab)  # reverse-DNS id: desktop file, icon, metainfo

if(IMPLAB_BUILD_UI)
  install(FILES resources/${IMPLAB_APP_ID}.desktop
    DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/applications)
  install(FILES resources/icons/${IMPLAB_APP_ID}.svg
    DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/icons/hicolor/scalable/apps)
  install(FILES resources/${IMPLAB_APP_ID}.metainfo.xml
    DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/metainfo)
endif()
# The README with the picture it shows (its link is relative), and the model document.
set(implab_docdir ${CMAKE_INSTALL_DATAROOTDIR}/doc/impedance-lab)
install(FILES README.md core/MODEL.md DESTINATION ${implab_docdir})
install(FILES resources/screenshot.png DESTINATION ${implab_docdir}/resources)

set(IMPLAB_PACKAGE_MAINTAINER "Impedance Lab developers <impedance-lab@example.org>"
  CACHE STRING "Maintainer field of the Debian package: Name <address>")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME impedance-lab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "Impedance Lab")
set(CPACK_PACKAGE_CONTACT "${IMPLAB_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "interactive simulator of the impedance control of a two-link arm")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
# Into the build folder, wherever cpack is started from (`cpack --preset release` at the top).
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR})
# The file name Debian's tools use: impedance-lab_0.1.0_amd64.deb.
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${IMPLAB_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Depends computed from the executables' shared libraries by dpkg-shlibdeps (dpkg-dev), not
# written by hand: Qt 6 (Widgets, Charts, Svg and what they need), Box2D, the C++ runtime. Eigen,
# nlohmann-json and CLI11 are header-only. The offscreen and xcb platform plugins come with
# libqt6gui6, the SVG icon engine with libqt6svg6.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# What shlibdeps cannot see: the Python module needs python3 and NumPy; --video needs ffmpeg.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-numpy, ffmpeg")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-distributed, python3-matplotlib")
# The long description; the synopsis line above it is CPACK_PACKAGE_DESCRIPTION_SUMMARY. Lines
# under 80 columns, "." for an empty line (Debian's control-file rules).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
"Impedance Lab simulates a planar two-link arm that follows a Cartesian
trajectory under computed-torque control, against a wall modelled as a
one-sided spring-damper, with a position-based impedance filter
(Mt e'' + Dt e' + Kt e = f) that bends the reference so that the contact
force stays a few newtons instead of growing to hundreds. It reproduces a
published MATLAB/Simulink study of the impedance control of a 2-DOF serial
manipulator, and lets students and engineers tune Mt, Dt and Kt live.
.
impedance-lab is the desktop program (Qt 6); impedance-lab-cli runs scenarios
headless and writes CSV data, JSON records and figures.")
include(CPack)
