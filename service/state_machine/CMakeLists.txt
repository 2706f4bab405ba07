# The actuator state machine: pure C++, no DDS, no threads (RT-safe).
add_library(isa_state_machine STATIC src/state_machine.cpp)
add_library(isa::state_machine ALIAS isa_state_machine)
target_include_directories(isa_state_machine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(isa_state_machine PUBLIC cxx_std_20)
