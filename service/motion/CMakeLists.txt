# isa::motion: motion commands, setpoint interpolation and the demand pipeline.
