# The daemon's parts (command rights, id conflicts, tuning decisions, faults, the setpoint
# queue; the QoS mismatch monitor on a private loopback domain).
add_executable(isa_daemon_tests command_gate_test.cpp conflict_monitor_test.cpp tuning_test.cpp
  qos_mismatch_monitor_test.cpp setpoint_queue_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/control/allocation_counter.cpp)
target_include_directories(isa_daemon_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/control
                           ${PROJECT_SOURCE_DIR}/service/daemon/src)
target_link_libraries(isa_daemon_tests PRIVATE isa_daemon isa_idl_test_support GTest::gtest_main)
target_compile_definitions(isa_daemon_tests PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_daemon_tests DISCOVERY_TIMEOUT 30)
