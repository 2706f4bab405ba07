# Supervision (fault monitors, safe state) tests; the counting allocator of tests/control
# proves step() allocates nothing.
add_executable(isa_supervision_tests
  channel_check_test.cpp
  fault_monitor_test.cpp
  safe_action_test.cpp
  supervised_loop_test.cpp
  link_check_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/control/allocation_counter.cpp)
target_include_directories(isa_supervision_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/control)
target_link_libraries(isa_supervision_tests PRIVATE isa::supervision GTest::gtest_main)
target_compile_definitions(isa_supervision_tests PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_supervision_tests DISCOVERY_TIMEOUT 30)
