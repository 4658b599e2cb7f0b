# The layer rules of docs/architecture.md checked on the sources: every
# #include of the product against the doc's layer table, and the size bound
# on a product source file. Plain C++ (std::filesystem); reads the tree.
add_executable(test_layer_rules test_layer_rules.cpp)
target_link_libraries(test_layer_rules PRIVATE GTest::gtest_main)
target_compile_definitions(test_layer_rules PRIVATE RELOKI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
reloki_target_defaults(test_layer_rules)
gtest_discover_tests(test_layer_rules
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 60)
