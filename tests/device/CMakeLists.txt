# device/ tests (GoogleTest; fake ports and QSignalSpy where Qt is involved).
function(reloki_device_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE reloki::device GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE RELOKI_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  reloki_qt_defaults(${name})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS unit TIMEOUT 120)
endfunction()

reloki_device_test(test_protocol test_protocol.cpp)
reloki_device_test(test_board_session test_board_session.cpp FakeLink.h)
target_link_libraries(test_board_session PRIVATE Qt6::Test)
reloki_device_test(test_parameter_client test_parameter_client.cpp FakeLink.h)
target_link_libraries(test_parameter_client PRIVATE Qt6::Test)
reloki_device_test(test_pipeline test_pipeline.cpp FakeLink.h)
target_link_libraries(test_pipeline PRIVATE Qt6::Test)
reloki_device_test(test_recorder test_recorder.cpp FakeLink.h)
target_link_libraries(test_recorder PRIVATE reloki::sim Qt6::Sql Qt6::Test)
