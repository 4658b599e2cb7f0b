# device/sim: the simulated ReLoki board. The physics, the board and the
# fault injector are plain C++; SimLink (a Link) and SimulatedSweepRecording are
# the QObjects. The board's frames go through firmware/'s C library (BoardWire).
add_library(reloki_sim STATIC
  BoardParameters.h BoardParameters.cpp
  BoardWire.h BoardWire.cpp
  DistortionField.h DistortionField.cpp
  FaultInjector.h FaultInjector.cpp
  FirmwareStructs.h FirmwareStructs.cpp
  PtySim.h PtySim.cpp
  RadioPhysics.h RadioPhysics.cpp
  Rng.h Rng.cpp
  RppTiming.h RppTiming.cpp
  ScenarioConfig.h ScenarioConfig.cpp
  SimLink.h SimLink.cpp
  SimWorld.h SimWorld.cpp
  SimulatedBoard.h SimulatedBoard.cpp
  SimulatedSession.h SimulatedSession.cpp
  SimulatedSweepRecording.h SimulatedSweepRecording.cpp
  TrackingEvaluation.h TrackingEvaluation.cpp
  SwarmEvaluation.h SwarmEvaluation.cpp
)
add_library(reloki::sim ALIAS reloki_sim)
target_include_directories(reloki_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_sim PUBLIC reloki::device reloki::model Qt6::Core PRIVATE reloki::firmware)
reloki_qt_defaults(reloki_sim)
