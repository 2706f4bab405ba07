# Motion commands, setpoint interpolation and the demand pipeline; the counting allocator is
# the control tests' own.
add_executable(isa_motion_tests
  motion_spec_test.cpp
  setpoint_interpolator_test.cpp
  sine_profile_test.cpp
  motion_runner_test.cpp
  sweep_test.cpp
  demand_pipeline_test.cpp
  demand_pipeline_invariants_test.cpp
  stopping_test.cpp
  closed_loop_sweep_test.cpp
  continuity.cpp
  ${PROJECT_SOURCE_DIR}/tests/control/allocation_counter.cpp)
target_include_directories(isa_motion_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/control)
target_link_libraries(isa_motion_tests PRIVATE isa::motion GTest::gtest_main)
gtest_discover_tests(isa_motion_tests DISCOVERY_TIMEOUT 30)
