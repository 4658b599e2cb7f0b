# bridge: the station's data served live to Foxglove over the Foxglove
# WebSocket protocol (docs/foxglove.md). Qt Core and Qt WebSockets; no widgets.
add_library(reloki_bridge STATIC
  FoxgloveAddress.h FoxgloveAddress.cpp
  FoxgloveServer.h FoxgloveServer.cpp
  FoxgloveFeed.h FoxgloveFeed.cpp
  FoxglovePipelineServer.h FoxglovePipelineServer.cpp
  FoxgloveServing.h FoxgloveServing.cpp
)
add_library(reloki::bridge ALIAS reloki_bridge)
target_include_directories(reloki_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_bridge PUBLIC reloki::model reloki::device Qt6::Core Qt6::WebSockets)
reloki_qt_defaults(reloki_bridge)
