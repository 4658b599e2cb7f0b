# bridge/ tests (GoogleTest): the Foxglove WebSocket server driven by Qt
# WebSockets clients in the same process, on loopback.
add_executable(test_foxglove_server test_foxglove_server.cpp)
target_link_libraries(test_foxglove_server PRIVATE reloki::bridge reloki::test_main Qt6::WebSockets)
reloki_qt_defaults(test_foxglove_server)
gtest_discover_tests(test_foxglove_server
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 180)

add_executable(test_foxglove_address test_foxglove_address.cpp)
target_link_libraries(test_foxglove_address PRIVATE reloki::bridge reloki::test_main)
reloki_qt_defaults(test_foxglove_address)
gtest_discover_tests(test_foxglove_address
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 120)
