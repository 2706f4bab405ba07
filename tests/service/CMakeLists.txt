# Service tests that need no DDS.
add_executable(isa_service_tests state_machine_test.cpp)
target_link_libraries(isa_service_tests PRIVATE isa::state_machine GTest::gtest_main)
gtest_discover_tests(isa_service_tests DISCOVERY_TIMEOUT 30)
