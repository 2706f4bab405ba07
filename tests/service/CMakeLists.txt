# Service tests that need no DDS.
add_executable(isa_service_tests
  state_machine_test.cpp
  service_config_test.cpp)
target_link_libraries(isa_service_tests PRIVATE isa::state_machine isa::service_config
                      GTest::gtest_main)
target_compile_definitions(isa_service_tests PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_service_tests DISCOVERY_TIMEOUT 30)
