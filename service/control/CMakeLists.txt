# Controllers, estimators and demand shaping: pure functions of (sensor frame, demand, tuning).
# No threads, no DDS, no clocks.
isa_add_library(control
  SOURCES
    src/nominal_model.cpp
    src/state_estimator.cpp
    src/gain_inversion.cpp
    src/exact_gain_inversion.cpp
    src/boundary_layer.cpp
    src/smc_tuning.cpp
    src/sliding_mode_controller.cpp
    src/linear_controller.cpp
    src/linear_demand_filter.cpp
    src/trajectory_generator.cpp
    src/demand_shaper.cpp
    src/controller_selector.cpp
  LINK isa::config isa::plant)
# The wire's value ranges (header-only, no DDS), shared with the clients.
target_include_directories(isa_control PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/idl/include>)
