# scene3d: the only place VTK appears. SceneView.h and CameraState.h are the
# public, VTK-free headers (with NeighbourMarker.h and CoverageCell.h); the *Layer files,
# OffscreenGlTarget and VtkInputBridge are internal (VtkInputBridge and the layers include VTK).
add_library(reloki_scene3d STATIC
  CameraState.h CameraState.cpp
  ImageStats.h ImageStats.cpp
  SceneView.h SceneView.cpp
  OffscreenGlTarget.h OffscreenGlTarget.cpp
  VtkInputBridge.h VtkInputBridge.cpp
  NeighbourMarker.h
  NeighbourLayer.h NeighbourLayer.cpp
  BoardFrameLayer.h BoardFrameLayer.cpp
  ArrayLayer.h ArrayLayer.cpp
  CoverageCell.h
  CoverageLayer.h CoverageLayer.cpp
  SceneText.h SceneText.cpp
)
add_library(reloki::scene3d ALIAS reloki_scene3d)
target_include_directories(reloki_scene3d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_scene3d
  PUBLIC reloki::model Qt6::Widgets Qt6::OpenGL
  PRIVATE
    VTK::CommonCore VTK::CommonDataModel VTK::CommonMath VTK::FiltersCore
    VTK::FiltersSources VTK::InteractionStyle VTK::RenderingAnnotation
    VTK::RenderingCore VTK::RenderingFreeType VTK::RenderingOpenGL2
    VTK::RenderingUI)
reloki_qt_defaults(reloki_scene3d)
# Registers the OpenGL2, FreeType and interaction-style factory overrides;
# without it vtkRenderer::New() and friends return abstract objects.
vtk_module_autoinit(TARGETS reloki_scene3d MODULES
  VTK::InteractionStyle VTK::RenderingFreeType VTK::RenderingOpenGL2
  VTK::RenderingCore VTK::RenderingUI)
