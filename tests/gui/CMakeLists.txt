# Qt Test executables for widgets/, scene3d/ and the station window.
#   unit, gui: Qt's offscreen platform; windows take the placeholder scene.
#   gl:        a real X server with QT_QPA_PLATFORM=xcb; run ctest under
#              xvfb-run -a -s "-screen 0 1600x1000x24" (VTK needs real GL).

# Settings and runtime files stay in the build tree, never the user's home.
set(gui_test_home ${CMAKE_CURRENT_BINARY_DIR}/home)
file(MAKE_DIRECTORY ${gui_test_home}/config ${gui_test_home}/runtime)
file(CHMOD ${gui_test_home}/runtime DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)

set(gui_test_env
  QT_FONT_DPI=96
  QT_SCALE_FACTOR=1
  XDG_CONFIG_HOME=${gui_test_home}/config
  XDG_RUNTIME_DIR=${gui_test_home}/runtime
  LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0)

# Under ASan, Mesa's software driver is preloaded for the gl tests: Mesa
# dlclose()s it when Qt closes the X display, and LeakSanitizer then reports
# the driver's still-referenced allocations as leaks from an unknown module
# that no suppression can name. Kept mapped, they stay reachable.
set(gl_test_env)
if(RELOKI_SANITIZE)
  find_file(RELOKI_MESA_SWRAST swrast_dri.so
    PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri /usr/lib64/dri /usr/lib/dri
    NO_DEFAULT_PATH)
  if(RELOKI_MESA_SWRAST)
    list(APPEND gl_test_env LD_PRELOAD=${RELOKI_MESA_SWRAST} ASAN_OPTIONS=verify_asan_link_order=0)
  endif()
endif()

# reloki_gui_test(<name> LABEL <unit|gui|gl> TIMEOUT <s> LIBS <libs...>)
function(reloki_gui_test name)
  cmake_parse_arguments(arg "" "LABEL;TIMEOUT" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE Qt6::Test reloki::test_support ${arg_LIBS})
  reloki_qt_defaults(${name})
  target_compile_definitions(${name} PRIVATE
    RELOKI_STATION_EXE="$<TARGET_FILE:reloki-station>"
    RELOKI_VERSION="${PROJECT_VERSION}")
  add_test(NAME ${name} COMMAND ${name})
  if(arg_LABEL STREQUAL "gl")
    set(env QT_QPA_PLATFORM=xcb ${gui_test_env} ${gl_test_env})
  else()
    set(env QT_QPA_PLATFORM=offscreen ${gui_test_env})
  endif()
  # The timeout as the COST, as tests/e2e's: the longest allowed start first.
  set_tests_properties(${name} PROPERTIES
    LABELS ${arg_LABEL}
    TIMEOUT ${arg_TIMEOUT}
    COST ${arg_TIMEOUT}
    ENVIRONMENT "${env}")
endfunction()

reloki_gui_test(test_station_options LABEL unit TIMEOUT 30
  LIBS reloki::station_ui Qt6::Core)
reloki_gui_test(test_array_pairs_model LABEL gui TIMEOUT 60
  LIBS reloki::widgets reloki::model Qt6::Widgets)
reloki_gui_test(test_main_window LABEL gui TIMEOUT 60
  LIBS reloki::station_ui Qt6::Widgets)
reloki_gui_test(test_station_cli LABEL gui TIMEOUT 180
  LIBS Qt6::Core Qt6::Gui Qt6::Network)
add_dependencies(test_station_cli reloki-station)
# --foxglove: the reference Foxglove client of tests/mcap.
target_compile_definitions(test_station_cli PRIVATE RELOKI_MCAP_DIR="${CMAKE_SOURCE_DIR}/tests/mcap")
# A recording it cannot replay: refused before any window, on the terminal
# or, without one, in a message box.
reloki_gui_test(test_station_bad_input LABEL gui TIMEOUT 180
  LIBS reloki::device reloki::sim Qt6::Sql Qt6::Core)
add_dependencies(test_station_bad_input reloki-station)
reloki_gui_test(test_scene_view LABEL gl TIMEOUT 180
  LIBS reloki::station_ui reloki::scene3d Qt6::Widgets Qt6::OpenGLWidgets)
reloki_gui_test(test_station_screenshot LABEL gl TIMEOUT 120
  LIBS reloki::station_ui Qt6::Gui)
add_dependencies(test_station_screenshot reloki-station)
# The window under the bench load (docs/performance.md): a smoke run of
# `reloki-station --bench`, no timing asserted.
reloki_gui_test(test_station_bench LABEL gl TIMEOUT 600
  LIBS reloki::device reloki::sim Qt6::Sql Qt6::Core)
add_dependencies(test_station_bench reloki-station)
set_tests_properties(test_station_bench PROPERTIES LABELS "gl;bench")
# bench/window on a window of the test's own: the bench's set-up, timing and reports.
reloki_gui_test(test_window_bench LABEL gui TIMEOUT 60
  LIBS reloki::window_bench Qt6::Widgets)
# scene3d/content: the markers and the coverage sphere the 3D view is given.
reloki_gui_test(test_scene_content LABEL gui TIMEOUT 60
  LIBS reloki::scene_content Qt6::Widgets)

# Data views of the station window (widgets/), offscreen.
reloki_gui_test(test_neighbour_table LABEL gui TIMEOUT 60
  LIBS reloki::widgets Qt6::Widgets)
reloki_gui_test(test_min_max_decimator LABEL unit TIMEOUT 30
  LIBS reloki::chart_data Qt6::Core)
reloki_gui_test(test_pair_phase_chart LABEL gui TIMEOUT 120
  LIBS reloki::widgets Qt6::Widgets Qt6::Charts)
reloki_gui_test(test_range_rate_chart LABEL gui TIMEOUT 120
  LIBS reloki::widgets Qt6::Widgets Qt6::Charts)
reloki_gui_test(test_view_export LABEL gui TIMEOUT 60
  LIBS reloki::widgets Qt6::Widgets Qt6::Charts)
reloki_gui_test(test_masked_rows_view LABEL gui TIMEOUT 60
  LIBS reloki::widgets Qt6::Widgets)
reloki_gui_test(test_board_health_view LABEL gui TIMEOUT 60
  LIBS reloki::widgets Qt6::Widgets)
reloki_gui_test(test_log_panel LABEL gui TIMEOUT 60
  LIBS reloki::widgets Qt6::Widgets)
reloki_gui_test(test_window_layout LABEL gui TIMEOUT 60
  LIBS reloki::widgets Qt6::Widgets)
# The window on a 1366 x 768 laptop screen: Qt's offscreen platform told of
# such a screen (the later QT_QPA_PLATFORM wins).
reloki_gui_test(test_station_laptop_screen LABEL gui TIMEOUT 120
  LIBS reloki::station_ui reloki::device reloki::sim Qt6::Widgets)
set_property(TEST test_station_laptop_screen APPEND PROPERTY ENVIRONMENT
  "QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/screens/laptop-1366x768.json")
# Chart axes, status counters and legends read on the same laptop screen.
reloki_gui_test(test_station_readability LABEL gui TIMEOUT 120
  LIBS reloki::station_ui reloki::device reloki::sim Qt6::Widgets Qt6::Charts)
set_property(TEST test_station_readability APPEND PROPERTY ENVIRONMENT
  "QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/screens/laptop-1366x768.json")
# How the window uses a laptop's, a 1600 x 1000 and a 1920 x 1080 screen:
# one executable, a test per screen.
reloki_gui_test(test_station_screen_use LABEL gui TIMEOUT 120
  LIBS reloki::station_ui reloki::widgets reloki::device reloki::sim Qt6::Widgets)
set_property(TEST test_station_screen_use APPEND PROPERTY ENVIRONMENT
  "QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/screens/laptop-1366x768.json")
foreach(screen 1600x1000 1920x1080)
  add_test(NAME test_station_screen_use_${screen} COMMAND test_station_screen_use)
  set_tests_properties(test_station_screen_use_${screen} PROPERTIES LABELS gui TIMEOUT 120
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;${gui_test_env};QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/screens/desktop-${screen}.json")
endforeach()
# Nothing users read first elided or cut on a laptop's and a 1920 x 1080
# screen: one executable, a test per screen.
reloki_gui_test(test_station_nothing_clipped LABEL gui TIMEOUT 120
  LIBS reloki::station_ui reloki::widgets reloki::device reloki::sim Qt6::Widgets)
set_property(TEST test_station_nothing_clipped APPEND PROPERTY ENVIRONMENT
  "QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/screens/laptop-1366x768.json")
add_test(NAME test_station_nothing_clipped_1920x1080 COMMAND test_station_nothing_clipped)
set_tests_properties(test_station_nothing_clipped_1920x1080 PROPERTIES LABELS gui TIMEOUT 120
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;${gui_test_env};QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/screens/desktop-1920x1080.json")
reloki_gui_test(test_station_window LABEL gl TIMEOUT 240
  LIBS reloki::station_ui reloki::scene3d reloki::widgets reloki::device reloki::sim Qt6::Widgets Qt6::OpenGLWidgets)
# Boards named by their board id in every view, a colour per neighbour.
reloki_gui_test(test_station_board_identity LABEL gl TIMEOUT 480
  LIBS reloki::station_ui reloki::scene3d reloki::scene_content reloki::widgets reloki::device reloki::sim Qt6::Widgets Qt6::OpenGLWidgets)
reloki_gui_test(test_station_recording LABEL gl TIMEOUT 300
  LIBS reloki::station_ui reloki::scene3d reloki::widgets reloki::device reloki::sim Qt6::Widgets Qt6::OpenGLWidgets)
# The replay window on a session fixture, driven by its keys.
reloki_gui_test(test_station_replay LABEL gl TIMEOUT 240
  LIBS reloki::station_ui reloki::scene3d reloki::widgets reloki::device reloki::sim Qt6::Sql Qt6::Widgets Qt6::OpenGLWidgets)

# The board configuration editor: on its own (offscreen), and in the window
# with a simulated and a fake board through the pipeline (gl).
reloki_gui_test(test_config_editor LABEL gui TIMEOUT 120
  LIBS reloki::widgets Qt6::Widgets)
reloki_gui_test(test_config_editor_window LABEL gl TIMEOUT 300
  LIBS reloki::station_ui reloki::scene3d reloki::widgets reloki::device reloki::sim Qt6::Widgets Qt6::OpenGLWidgets)
target_link_libraries(test_config_editor_window PRIVATE reloki::fake_link)
# A board behind a real pseudo-terminal: `reloki sim --pty`.
target_compile_definitions(test_config_editor_window PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
add_dependencies(test_config_editor_window reloki)

# The window on a board behind `reloki sim --pty` that stops reading (gl).
reloki_gui_test(test_station_stalled_board LABEL gl TIMEOUT 180
  LIBS reloki::station_ui reloki::scene3d reloki::widgets reloki::device Qt6::Widgets Qt6::OpenGLWidgets)
target_compile_definitions(test_station_stalled_board PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
add_dependencies(test_station_stalled_board reloki)

# The Connections dock on real pseudo-terminals: `reloki sim --pty` boards
# and a terminal with no board behind it.
reloki_gui_test(test_station_connections LABEL gui TIMEOUT 240
  LIBS reloki::station_ui reloki::scene3d reloki::widgets reloki::device Qt6::Widgets)
target_compile_definitions(test_station_connections PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
add_dependencies(test_station_connections reloki)
target_link_libraries(test_station_connections PRIVATE util)
# Alone: it closes a board's pseudo-terminal and watches its row go
# "reconnecting" on the old path; a test beside it that opens a terminal
# then may be given that path's number, and the row would reconnect to
# that other test's board.
set_tests_properties(test_station_connections PROPERTIES RUN_SERIAL TRUE)

# Tools > Board conformance… on boards served by `reloki sim --pty`.
reloki_gui_test(test_board_conformance LABEL gui TIMEOUT 300
  LIBS reloki::station_ui reloki::widgets reloki::services reloki::device Qt6::Widgets)
target_compile_definitions(test_board_conformance PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
add_dependencies(test_board_conformance reloki)

# The calibration wizard in the window against the simulated sweep rig (gl).
reloki_gui_test(test_calibration_wizard LABEL gl TIMEOUT 600
  LIBS reloki::station_ui reloki::scene3d reloki::widgets reloki::device reloki::sim Qt6::Widgets Qt6::OpenGLWidgets)

# The covariance map heatmap and comparison (widgets/), offscreen, on
# sweeps `reloki sweep --simulate` records.
reloki_gui_test(test_covariance_map_view LABEL gui TIMEOUT 240
  LIBS reloki::widgets reloki::device Qt6::Widgets)
target_compile_definitions(test_covariance_map_view PRIVATE RELOKI_CLI="$<TARGET_FILE:reloki>")
add_dependencies(test_covariance_map_view reloki)

# The sweep wizard in the window: the simulated rig's cell markers, and a
# manual rig redone, closed and resumed from its session file (gl).
reloki_gui_test(test_sweep_wizard LABEL gl TIMEOUT 900
  LIBS reloki::station_ui reloki::scene3d reloki::widgets reloki::device reloki::sim Qt6::Widgets Qt6::OpenGLWidgets)
