# The closed loop (service/loop): faults and the safe state, the ordered command inbox, loop
# stalls, all on the simulated plant in simulated time.
add_executable(isa_loop_tests closed_loop_fault_test.cpp inbox_test.cpp stall_test.cpp
  link_fault_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/control/allocation_counter.cpp)
target_include_directories(isa_loop_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/control
                           ${PROJECT_SOURCE_DIR}/tests/daemon)
target_link_libraries(isa_loop_tests PRIVATE isa::loop isa::service_config GTest::gtest_main)
target_compile_definitions(isa_loop_tests PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_loop_tests DISCOVERY_TIMEOUT 30)
