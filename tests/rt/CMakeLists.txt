# isa::rt: hand-offs, wake-up and periodic loop. The allocation counter proves the loop
# path allocates nothing (allocation_counter_test.cpp checks that it counts aligned new).
add_executable(isa_rt_tests
  spsc_ring_test.cpp
  latest_value_test.cpp
  wakeup_test.cpp
  latency_histogram_test.cpp
  periodic_loop_test.cpp
  allocation_counter_test.cpp
  ../control/allocation_counter.cpp)
target_link_libraries(isa_rt_tests PRIVATE isa::rt GTest::gtest_main)
target_include_directories(isa_rt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../control)
gtest_discover_tests(isa_rt_tests DISCOVERY_TIMEOUT 30)
