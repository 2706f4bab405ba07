# The actuator state machine: pure C++, no DDS, no threads (RT-safe).
isa_add_library(state_machine SOURCES src/state_machine.cpp)
