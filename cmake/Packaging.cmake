# The Debian package (scripts/package, docs/packaging.md): CPack's DEB
# generator over the install rules of app/ and resources/.

# Packaging and installing build nothing: scripts/package builds the
# targets the package holds (the programs and reloki_package_files), not
# the tests and benchmarks that `all` holds as well.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(RELOKI_PACKAGE_MAINTAINER "ReLoki Station maintainers <maintainers@reloki.invalid>"
    CACHE STRING "The Maintainer field of the Debian package")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME reloki-station)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${RELOKI_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_VENDOR "ReLoki Station maintainers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
# The Description's long text, in lines Debian's tools keep as they are.
string(JOIN "\n" CPACK_PACKAGE_DESCRIPTION
  "ReLoki Station connects to ReLoki boards over USB serial, recomputes"
  "every neighbour's bearing from the raw phase differences of the board's"
  "four-antenna array, and shows, records and configures what the boards see."
  "The package holds the station window (reloki-station), the command-line"
  "tool (reloki), the desktop entry, and a udev rule that lets the user"
  "logged in at the seat open the boards' USB serial ports.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The libraries the programs link, found by dpkg-shlibdeps; the Qt plugins
# loaded at run time are no link, so they are named: the platform plugins
# (xcb, wayland, offscreen) and SQLite for the session recordings.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins, libqt6sql6-sqlite")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)
# The install rules, as scripts/package runs them: no source package.
set(CPACK_SOURCE_GENERATOR "")

include(CPack)
