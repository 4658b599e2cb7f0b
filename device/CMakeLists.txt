# device: every byte that crosses a wire or a file, and the threads that move
# them. Qt Core, SerialPort and Sql; never a dialog.
# SQLite's own API writes a recording's hot rows (RecorderWorker).
find_package(SQLite3 REQUIRED)
add_library(reloki_device STATIC
  BoardEstimator.h BoardEstimator.cpp
  BoardInfo.h BoardInfo.cpp
  BoardSession.h BoardSession.cpp
  CalibrationRun.h CalibrationRun.cpp
  Conformance.h Conformance.cpp
  ByteIo.h
  Crc32.h Crc32.cpp
  Frame.h Frame.cpp
  FrameDecoder.h FrameDecoder.cpp
  HostClock.h
  Link.h
  McapWriter.h McapWriter.cpp
  Messages.h Messages.cpp
  NeighbourSample.h NeighbourSample.cpp
  NeighbourTracks.h NeighbourTracks.cpp
  ParameterClient.h ParameterClient.cpp
  Pipeline.h Pipeline.cpp
  Recorder.h Recorder.cpp
  RecorderFileLock.h RecorderFileLock.cpp
  RecorderWorker.h RecorderWorker.cpp
  RecorderInbox.h RecorderInbox.cpp
  RecorderSchema.h RecorderSchema.cpp
  RowBatch.h RowBatch.cpp
  SqliteErrors.h SqliteErrors.cpp
  ReplayLink.h ReplayLink.cpp
  SaveWholeFile.h
  SerialLink.h SerialLink.cpp
  SerialPortCatalog.h SerialPortCatalog.cpp
  SerialPortLock.h SerialPortLock.cpp
  SerialWorker.h SerialWorker.cpp
  SessionFileName.h SessionFileName.cpp
  SessionMcapExport.h SessionMcapExport.cpp
  SessionReader.h SessionReader.cpp
  SessionReaderCsv.h SessionReaderCsv.cpp
  SessionSweep.h SessionSweep.cpp
  SweepRun.h SweepRun.cpp
  SessionSchema.h
  StationState.h StationState.cpp
)
add_library(reloki::device ALIAS reloki_device)
target_include_directories(reloki_device PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_device
  PUBLIC reloki::model Qt6::Core Qt6::SerialPort Qt6::Sql
  PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3)
reloki_qt_defaults(reloki_device)
add_subdirectory(sim)
