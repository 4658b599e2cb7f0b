# Tests: GoogleTest for model/ and the command line, Qt Test for widgets/,
# scene3d/ and the station window. Labels: unit, gui, gl.
include(GoogleTest)
add_subdirectory(support)
add_subdirectory(architecture)
add_subdirectory(model)
add_subdirectory(cli)
add_subdirectory(device)
add_subdirectory(services)
add_subdirectory(bridge)
add_subdirectory(gui)
add_subdirectory(e2e)
add_subdirectory(sim)
add_subdirectory(firmware)
