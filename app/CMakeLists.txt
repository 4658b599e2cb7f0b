# app: the two programs. Composition roots and option parsing only.

# ---- reloki: the command-line tool --------------------------------------
add_executable(reloki
  reloki_main.cpp
  CliCommon.h CliCommon.cpp
  EstimateCommand.h EstimateCommand.cpp
  SimCommand.h SimCommand.cpp
)
target_link_libraries(reloki PRIVATE reloki::model reloki::device reloki::sim Qt6::Core)
reloki_qt_defaults(reloki)
target_compile_definitions(reloki PRIVATE RELOKI_VERSION="${PROJECT_VERSION}")

# ---- reloki-station: the GUI --------------------------------------------
add_executable(reloki-station
  station_main.cpp
)
target_link_libraries(reloki-station PRIVATE
  reloki::model reloki::device reloki::scene3d reloki::widgets
  Qt6::Widgets Qt6::OpenGLWidgets)
reloki_qt_defaults(reloki-station)

install(TARGETS reloki reloki-station RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
