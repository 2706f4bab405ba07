# isa::config: the strict loading of a described parameter set, every kind of field.
add_executable(isa_config_tests field_visitor_test.cpp)
target_link_libraries(isa_config_tests PRIVATE isa::config GTest::gtest_main)
gtest_discover_tests(isa_config_tests DISCOVERY_TIMEOUT 30)
