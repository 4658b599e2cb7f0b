# services/ tests (GoogleTest; the host and its services over in-process
# simulated boards, QSignalSpy for what they report).
function(reloki_services_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE reloki::services reloki::test_main Qt6::Test)
  reloki_qt_defaults(${name})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS unit TIMEOUT 180)
endfunction()

reloki_services_test(test_parameter_service test_parameter_service.cpp StationFixture.h)
reloki_services_test(test_activity_services test_activity_services.cpp StationFixture.h)
