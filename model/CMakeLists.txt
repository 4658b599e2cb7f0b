# model: the headless core. Plain C++20 with Eigen, no Qt anywhere.
add_library(reloki_model STATIC
  Angles.h
  AntennaPairs.h AntennaPairs.cpp
  ArrayFile.h ArrayFile.cpp
  ArrayGeometry.h ArrayGeometry.cpp
  BearingEstimator.h BearingEstimator.cpp
  BearingLowpass.h BearingLowpass.cpp
  BiasCalibration.h BiasCalibration.cpp
  CalibrationCollector.h CalibrationCollector.cpp
  CalibrationResult.h CalibrationResult.cpp
  CovarianceMap.h CovarianceMap.cpp
  Carrier.h Carrier.cpp
  ConfigChecks.h ConfigChecks.cpp
  ConfigFile.h ConfigFile.cpp
  CorrectionTable.h CorrectionTable.cpp CorrectionLearning.cpp CorrectionTableFile.cpp
  CorrectionStatistics.h
  Direction.h Direction.cpp
  JsonDepth.h
  EstimateCsv.h EstimateCsv.cpp
  FoxgloveSchemas.h FoxgloveSchemas.cpp
  FoxgloveClientMessage.h FoxgloveClientMessage.cpp
  MeasurementModel.h MeasurementModel.cpp
  NeighbourTracker.h NeighbourTracker.cpp
  MlBearingEstimator.h MlBearingEstimator.cpp
  BearingBound.h BearingBound.cpp
  AccuracyReport.h AccuracyReport.cpp
  SimulatedReadings.h SimulatedReadings.cpp
  SweepGrid.h SweepGrid.cpp
  SwarmPose.h SwarmPose.cpp
  SwarmEstimator.h SwarmEstimator.cpp
  SwarmCsv.h SwarmCsv.cpp
  TrackComparison.h TrackComparison.cpp
  EstimationSettings.h EstimationSettings.cpp
  NormalEquations.h NormalEquations.cpp
  NiceNumbers.h
  OutputFile.h OutputFile.cpp
  ParameterSchema.h ParameterSchema.cpp
  ParameterWrites.h ParameterWrites.cpp
  Result.h
  SoftwareRenderer.h
)
add_library(reloki::model ALIAS reloki_model)
target_include_directories(reloki_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_model
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
reloki_target_defaults(reloki_model)
# The hot numeric loops (the correction's look-ups, its node search) run
# over six pairs or many nodes at once only if the compiler may evaluate a
# choice's both sides and call sqrt without errno: neither changes a value.
target_compile_options(reloki_model PRIVATE -fno-math-errno -fno-trapping-math)
