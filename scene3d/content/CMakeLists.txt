# scene3d/content: what the 3D view draws, built from the station's state
# (the neighbour markers from a snapshot) and from the covariance map shown
# (the coverage sphere), as scene3d's VTK-free values. No VTK header: it
# includes only scene3d's public ones.
add_library(reloki_scene_content STATIC
  SceneNeighbours.h SceneNeighbours.cpp
  SceneCoverage.h SceneCoverage.cpp
  SceneSwarm.h SceneSwarm.cpp
)
add_library(reloki::scene_content ALIAS reloki_scene_content)
target_include_directories(reloki_scene_content PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_scene_content PUBLIC reloki::scene3d reloki::widgets reloki::device reloki::model Qt6::Widgets)
reloki_qt_defaults(reloki_scene_content)
