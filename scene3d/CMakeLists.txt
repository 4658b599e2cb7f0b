# scene3d: the only place VTK appears, behind VTK-free headers.
add_library(reloki_scene3d STATIC
  SceneView.h SceneView.cpp
)
add_library(reloki::scene3d ALIAS reloki_scene3d)
target_include_directories(reloki_scene3d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_scene3d PUBLIC reloki::model Qt6::Widgets Qt6::OpenGLWidgets)
reloki_qt_defaults(reloki_scene3d)
