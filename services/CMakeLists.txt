# services: what the window drives, one service per activity (parameters,
# calibration, recording, sweep, replay, estimation, conformance) over a small host of
# the pipeline thread. Qt Core only; never a widget or a dialog.
add_library(reloki_services STATIC
  PipelineHost.h PipelineHost.cpp
  ParameterService.h ParameterService.cpp
  CalibrationService.h CalibrationService.cpp
  ConformanceService.h ConformanceService.cpp
  RecordingService.h RecordingService.cpp
  SweepService.h SweepService.cpp
  ReplayService.h ReplayService.cpp
  EstimationService.h EstimationService.cpp
)
add_library(reloki::services ALIAS reloki_services)
target_include_directories(reloki_services PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_services PUBLIC reloki::model reloki::device reloki::sim Qt6::Core)
reloki_qt_defaults(reloki_services)
