# The real isa-service process on private loopback domains, driven over DDS.
add_executable(isa_service_process_tests
  service_fixture.cpp
  lifecycle_test.cpp
  watchdog_test.cpp
  ownership_test.cpp
  bad_input_test.cpp
  motion_test.cpp
  two_actuators_test.cpp
  v1_interface_test.cpp
  id_conflict_test.cpp
  all_stop_test.cpp
  wake_up_test.cpp
  stall_test.cpp
  setpoint_rules_test.cpp
  oscillation_test.cpp)
target_link_libraries(isa_service_process_tests PRIVATE isa_idl_test_support GTest::gtest_main)
target_compile_definitions(isa_service_process_tests PRIVATE
  ISA_SERVICE_EXE="$<TARGET_FILE:isa-service>"
  ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(isa_service_process_tests isa-service)
gtest_discover_tests(isa_service_process_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
