# isa::loop: the closed loop of one actuator (backend -> estimator -> demand pipeline ->
# controller selector -> fault monitor and link check -> safe state -> backend) and its one
# ordered command inbox. DDS-free and thread-free: the daemon's RT side, isa-sim, the tests
# and isa-bench all run this class.
isa_add_library(loop
  SOURCES src/closed_loop.cpp src/command_sender.cpp
  LINK isa::control isa::motion isa::supervision isa::state_machine isa::plant isa::rt)
