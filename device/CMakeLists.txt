# device: every byte that crosses a wire or a file, and the threads that move
# them. Qt Core, SerialPort and Sql; never a dialog.
# SQLite's own API writes a recording's hot rows (RecorderWorker).
find_package(SQLite3 REQUIRED)
add_library(reloki_device STATIC
  BoardEstimator.h BoardEstimator.cpp
  BoardInfo.h BoardInfo.cpp
  BoardSession.h BoardSession.cpp
  BorrowedLink.h BorrowedLink.cpp
  CalibrationRun.h CalibrationRun.cpp
  Conformance.h Conformance.cpp
  ByteIo.h
  Crc32.h Crc32.cpp
  FoxgloveChannels.h FoxgloveChannels.cpp
  Frame.h Frame.cpp
  FrameDecoder.h FrameDecoder.cpp
  HostClock.h
  Link.h
  LinkMonitor.h LinkMonitor.cpp
  McapWriter.h McapWriter.cpp
  Messages.h Messages.cpp
  NeighbourSample.h NeighbourSample.cpp
  NeighbourTracks.h NeighbourTracks.cpp
  ParameterClient.h ParameterClient.cpp
  BoardParameterSession.h BoardParameterSession.cpp
  BoardPresence.h BoardPresence.cpp
  Pipeline.h Pipeline.cpp
  PipelineRecording.h PipelineRecording.cpp
  PipelineReplay.h PipelineReplay.cpp
  Recorder.h Recorder.cpp
  RecorderFileLock.h RecorderFileLock.cpp
  internal/RecorderWorker.h internal/RecorderWorker.cpp
  internal/RecorderInbox.h internal/RecorderInbox.cpp
  internal/RecorderSchema.h internal/RecorderSchema.cpp
  internal/RowBatch.h internal/RowBatch.cpp
  internal/SqliteErrors.h internal/SqliteErrors.cpp
  internal/SweepEstimateBatch.h internal/SweepEstimateBatch.cpp
  ReplayLink.h ReplayLink.cpp
  ReplayMarkers.h ReplayMarkers.cpp
  RunLimit.h
  SaveWholeFile.h
  SerialLink.h SerialLink.cpp
  SerialPortCatalog.h SerialPortCatalog.cpp
  SerialPortLock.h SerialPortLock.cpp
  internal/SerialWorker.h internal/SerialWorker.cpp
  SessionFileName.h SessionFileName.cpp
  SessionMcapExport.h SessionMcapExport.cpp
  SessionReader.h SessionReader.cpp
  SessionReaderCsv.h SessionReaderCsv.cpp
  SessionSweep.h SessionSweep.cpp
  SweepRun.h SweepRun.cpp
  TimeText.h TimeText.cpp
  SessionSchema.h
  StationState.h StationState.cpp
  SwarmFeed.h SwarmFeed.cpp
  StationTopics.h StationTopics.cpp
)
add_library(reloki::device ALIAS reloki_device)
# internal/: what only device/ includes: the serial port's worker thread,
# the recorder thread's worker with its parts, and the pool a sweep's
# estimates run on.
target_include_directories(reloki_device
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(reloki_device
  PUBLIC reloki::model Qt6::Core Qt6::SerialPort Qt6::Sql
  PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3)
reloki_qt_defaults(reloki_device)
add_subdirectory(sim)
