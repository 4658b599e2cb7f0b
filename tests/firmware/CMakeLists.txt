# firmware/ tests (GoogleTest): the board-side C library against the
# station's own encoder, decoder and parameter schema.
function(reloki_firmware_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE reloki::firmware reloki::device GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  reloki_qt_defaults(${name})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS unit TIMEOUT 120)
endfunction()

reloki_firmware_test(test_firmware_encoder test_firmware_encoder.cpp FirmwareTestSupport.h)
# The station's values as the library's structs: the simulated board's own
# conversions (device/sim/FirmwareStructs), which these tests hold too.
target_link_libraries(test_firmware_encoder PRIVATE reloki::sim)
reloki_firmware_test(test_firmware_parser test_firmware_parser.cpp FirmwareTestSupport.h)
reloki_firmware_test(test_firmware_params test_firmware_params.cpp)
target_link_libraries(test_firmware_params PRIVATE reloki::param_table_source reloki::sim)
target_compile_definitions(test_firmware_params PRIVATE
  RELOKI_PARAM_TABLE_FILE="${CMAKE_SOURCE_DIR}/firmware/src/reloki_param_table.c")
