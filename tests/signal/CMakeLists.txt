# isa::signal: step metrics, the streaming sine fit and the sweep's crossings on analytic
# signals; the counting allocator is the control tests' own.
add_executable(isa_signal_tests
  step_metrics_test.cpp
  frequency_response_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/control/allocation_counter.cpp)
target_include_directories(isa_signal_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/control)
target_link_libraries(isa_signal_tests PRIVATE isa::signal GTest::gtest_main)
gtest_discover_tests(isa_signal_tests DISCOVERY_TIMEOUT 30)
