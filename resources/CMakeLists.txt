# resources: desktop integration (installed) and the application icon.
#
# icons/reloki-station.svg is the source of the icon; the PNGs beside it are
# renderings of it at fixed sizes (Qt here has no SVG image plugin, so the
# window icon and the fixed-size hicolor entries use the PNGs). Re-render
# them whenever the SVG changes.

set(RELOKI_ICON_SIZES 32 48 64 128 256)

install(FILES reloki-station.desktop
  DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES icons/reloki-station.svg
  DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
foreach(size IN LISTS RELOKI_ICON_SIZES)
  install(FILES icons/reloki-station-${size}.png
    DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps
    RENAME reloki-station.png)
endforeach()
