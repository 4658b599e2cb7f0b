# scene3d: the only place VTK appears. Its folder holds the public, VTK-free
# headers (SceneView.h, CameraState.h, NeighbourMarker.h, SwarmBoardMarker.h, CoverageCell.h,
# ImageStats.h); internal/ holds what only scene3d includes: the *Layer files,
# SceneText, CaptionLayout, IdLabels, OffscreenGlTarget and VtkInputBridge (the layers and the bridge
# include VTK). internal/ is a PRIVATE include directory.
add_library(reloki_scene3d STATIC
  CameraState.h CameraState.cpp
  ImageStats.h ImageStats.cpp
  SceneView.h SceneView.cpp
  internal/OffscreenGlTarget.h internal/OffscreenGlTarget.cpp
  internal/VtkInputBridge.h internal/VtkInputBridge.cpp
  NeighbourMarker.h
  SwarmBoardMarker.h
  internal/SwarmLayer.h internal/SwarmLayer.cpp
  internal/NeighbourLayer.h internal/NeighbourLayer.cpp
  internal/BoardFrameLayer.h internal/BoardFrameLayer.cpp
  internal/ArrayLayer.h internal/ArrayLayer.cpp
  CoverageCell.h
  internal/CoverageLayer.h internal/CoverageLayer.cpp
  internal/SceneText.h internal/SceneText.cpp
  internal/CaptionLayout.h internal/CaptionLayout.cpp
  internal/IdLabels.h internal/IdLabels.cpp
)
add_library(reloki::scene3d ALIAS reloki_scene3d)
target_include_directories(reloki_scene3d
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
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
