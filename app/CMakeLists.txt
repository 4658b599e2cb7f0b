# app: the two programs. Composition roots and option parsing only.

# ---- reloki: the command-line tool --------------------------------------
# What both programs share: exit codes, option and stop-signal helpers.
# Built once, linked by both.
add_library(reloki_cli_support STATIC
  CliCommon.h CliCommon.cpp
  CommandOptions.h CommandOptions.cpp
)
add_library(reloki::cli_support ALIAS reloki_cli_support)
target_include_directories(reloki_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_cli_support PUBLIC reloki::model Qt6::Core)
reloki_qt_defaults(reloki_cli_support)

add_executable(reloki
  reloki_main.cpp
  Commands.h
  AccuracyCommand.cpp
  BenchCommand.cpp
  BoardSources.h BoardSources.cpp
  BoardTask.h BoardTask.cpp
  BridgeCommand.cpp
  CalibrateCommand.cpp
  CliRecording.h CliRecording.cpp
  ConfigCommand.cpp
  ConformCommand.cpp
  CorrectionCommand.cpp
  CovmapCommand.cpp
  EstimateCommand.cpp
  ExportCommand.h ExportCommand.cpp
  InfoCommand.cpp
  MonitorCommand.cpp
  RecordCommand.cpp
  ReplayCommand.cpp
  SimCommand.cpp
  SimOptions.h SimOptions.cpp
  SwarmCommand.cpp
  SweepCommand.cpp
  TrackCommand.cpp
)
# chart_data: the chart decimation `reloki bench` measures; no Widgets or Charts.
target_link_libraries(reloki PRIVATE reloki::cli_support reloki::measure reloki::chart_data reloki::model reloki::device reloki::sim reloki::bridge Qt6::Core)
reloki_qt_defaults(reloki)
target_compile_definitions(reloki PRIVATE RELOKI_VERSION="${PROJECT_VERSION}")

# ---- reloki-station: the GUI --------------------------------------------
# The window and option parsing live in a library so tests/gui can build
# the same MainWindow the program shows.
add_library(reloki_station_ui STATIC
  MainWindow.h MainWindow.cpp
  MainWindowFoxglove.cpp
  MainWindowHelp.cpp
  MainWindowLayout.cpp
  MainWindowSwarm.cpp
  MainWindowTools.cpp
  StationOptions.h StationOptions.cpp
)
add_library(reloki::station_ui ALIAS reloki_station_ui)
target_include_directories(reloki_station_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_station_ui PUBLIC
  reloki::cli_support reloki::window_bench reloki::model reloki::device reloki::sim reloki::services reloki::scene3d reloki::scene_content reloki::widgets reloki::bridge Qt6::Widgets Qt6::OpenGLWidgets)
reloki_qt_defaults(reloki_station_ui)
# Help > Documentation reads docs/ where it is installed, else in the checkout.
target_compile_definitions(reloki_station_ui PRIVATE
  RELOKI_INSTALLED_DOCS="${CMAKE_INSTALL_DOCDIR}"
  RELOKI_SOURCE_DOCS="${PROJECT_SOURCE_DIR}/docs")

add_executable(reloki-station
  station_main.cpp
)
target_link_libraries(reloki-station PRIVATE
  reloki::station_ui reloki::model reloki::device reloki::scene3d reloki::widgets
  Qt6::Widgets Qt6::OpenGLWidgets)
reloki_qt_defaults(reloki-station)
target_compile_definitions(reloki-station PRIVATE RELOKI_VERSION="${PROJECT_VERSION}")
set(station_icons)
foreach(size 32 48 64 128 256)
  list(APPEND station_icons ${PROJECT_SOURCE_DIR}/resources/icons/reloki-station-${size}.png)
endforeach()
qt_add_resources(reloki-station station_icons
  PREFIX /reloki
  BASE ${PROJECT_SOURCE_DIR}/resources
  FILES ${station_icons})

install(TARGETS reloki reloki-station RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
