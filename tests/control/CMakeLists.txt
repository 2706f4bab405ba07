# One binary for the controller suites; the closed-loop helpers live in support/.
add_executable(isa_control_tests
  state_estimator_test.cpp
  gain_inversion_test.cpp
  exact_gain_inversion_test.cpp
  boundary_layer_test.cpp
  sliding_mode_closed_loop_test.cpp
  exact_inversion_closed_loop_test.cpp
  sliding_condition_test.cpp
  smc_tuning_test.cpp
  closed_loop.cpp
  allocation_counter.cpp
  linear_controller_test.cpp
  linear_demand_filter_test.cpp
  trajectory_generator_test.cpp
  time_optimal_move.cpp
  demand_shaper_test.cpp
  controller_selector_test.cpp
)
# The closed-loop tests share the study's step metrics and instability criterion (isa::sim).
target_link_libraries(isa_control_tests PRIVATE isa::control isa::loop isa::sim GTest::gtest_main)
gtest_discover_tests(isa_control_tests DISCOVERY_TIMEOUT 30)
