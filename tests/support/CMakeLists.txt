# tests/support: what the test folders share; no test folder includes
# another's headers.
#   reloki::test_support  the shared helpers, headers only: runs of the real
#                         binaries, the simulator behind a pty, waits, session
#                         fixtures, fake links and virtual boards, station
#                         samples, and ReferencePdoa.h (pdoa-math.md restated)
#   reloki::test_main     GoogleTest's main with the run's QCoreApplication,
#                         for every GoogleTest test that drives Qt objects
# Qt Test executables (tests/gui) make their application object with
# QTEST_MAIN (QApplication) or QTEST_GUILESS_MAIN (QCoreApplication).
add_library(reloki_test_support INTERFACE)
add_library(reloki::test_support ALIAS reloki_test_support)
target_include_directories(reloki_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(reloki_test_main STATIC TestMain.cpp)
add_library(reloki::test_main ALIAS reloki_test_main)
target_link_libraries(reloki_test_main PUBLIC reloki::test_support GTest::gtest Qt6::Core)
reloki_qt_defaults(reloki_test_main)

# reloki::fake_link: a Link that keeps what is written to it and delivers
# what a test feeds it (device/ and window tests); moc'd once, here.
add_library(reloki_fake_link STATIC FakeLink.h)
add_library(reloki::fake_link ALIAS reloki_fake_link)
target_link_libraries(reloki_fake_link PUBLIC reloki::test_support reloki::device Qt6::Core)
reloki_qt_defaults(reloki_fake_link)
