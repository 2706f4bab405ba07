# isa::motion: motion commands, setpoint interpolation and the demand pipeline.
isa_add_library(motion
  SOURCES
    src/motion_spec.cpp
    src/setpoint_interpolator.cpp
    src/sine_profile.cpp
    src/soft_limits.cpp
    src/stopping.cpp
    src/motion_runner.cpp
    src/demand_pipeline.cpp
  LINK isa::config isa::control isa::plant isa::signal)
