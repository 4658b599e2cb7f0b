# resources: desktop integration (installed) and the application icon.
#
# icons/reloki-station.svg is the source of the icon; the PNGs beside it are
# renderings of it at fixed sizes (Qt here has no SVG image plugin, so the
# window icon and the fixed-size hicolor entries use the PNGs). Re-render
# them whenever the SVG changes; 16, 22 and 24 are the 256 one scaled down
# (convert reloki-station-256.png -filter Lanczos -resize 16x16 ...).

set(RELOKI_ICON_SIZES 16 22 24 32 48 64 128 256)

install(FILES reloki-station.desktop
  DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES icons/reloki-station.svg
  DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
foreach(size IN LISTS RELOKI_ICON_SIZES)
  install(FILES icons/reloki-station-${size}.png
    DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps
    RENAME reloki-station.png)
endforeach()

# What the Debian package adds (cmake/Packaging.cmake, docs/packaging.md).
install(FILES packaging/io.github.reloki.Station.metainfo.xml
  DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
# udev reads /usr/lib/udev/rules.d; the rule sorts before 73-seat-late.rules.
install(FILES packaging/70-reloki-boards.rules
  DESTINATION lib/udev/rules.d)
install(FILES packaging/copyright
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The Foxglove layout on the station's channels (docs/foxglove.md), for
# Foxglove's Layouts > Import from file.
install(FILES foxglove-layout.json
  DESTINATION ${CMAKE_INSTALL_DATADIR}/reloki-station)

# The man pages from the programs' own --help and --version, and the
# changelog compressed as Debian wants it; built by scripts/package (not
# part of `all`: a sanitizer build's programs need not run at build time).
set(package_files ${CMAKE_CURRENT_BINARY_DIR}/package-files)
set(man_pages ${package_files}/reloki.1.gz ${package_files}/reloki-station.1.gz)
add_custom_command(OUTPUT ${man_pages}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${package_files}
  COMMAND help2man --no-info --name "command-line tool of the ReLoki UWB ground station"
          --include ${CMAKE_CURRENT_SOURCE_DIR}/packaging/reloki.h2m
          --output ${package_files}/reloki.1 $<TARGET_FILE:reloki>
  # Its --version says "ReLoki Station 0.1.0", which help2man would take
  # for a program named ReLoki.
  COMMAND help2man --no-info --name "ground station for ReLoki UWB relative-localisation boards"
          --version-string "reloki-station ${PROJECT_VERSION}"
          --include ${CMAKE_CURRENT_SOURCE_DIR}/packaging/reloki-station.h2m
          --output ${package_files}/reloki-station.1 $<TARGET_FILE:reloki-station>
  COMMAND gzip -9nf ${package_files}/reloki.1 ${package_files}/reloki-station.1
  DEPENDS reloki reloki-station packaging/reloki.h2m packaging/reloki-station.h2m
  COMMENT "Man pages from reloki --help and reloki-station --help"
  VERBATIM)
add_custom_command(OUTPUT ${package_files}/changelog.gz
  COMMAND ${CMAKE_COMMAND} -E make_directory ${package_files}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/packaging/changelog ${package_files}/changelog
  COMMAND gzip -9nf ${package_files}/changelog
  DEPENDS packaging/changelog
  VERBATIM)
add_custom_target(reloki_package_files DEPENDS ${man_pages} ${package_files}/changelog.gz)
# OPTIONAL: `cmake --install` after a plain build installs the rest without
# them; tests/package/check-package checks that the package holds them.
install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 OPTIONAL)
install(FILES ${package_files}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)
