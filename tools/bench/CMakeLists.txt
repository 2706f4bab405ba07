# isa-bench: the simulated plant's cost per control period against CVODE on the same model,
# the controllers' update cost on a recorded closed-loop trace, and the service's whole RT
# cycle of one actuator.
find_package(benchmark REQUIRED)
add_executable(isa-bench main.cpp plant_bench.cpp control_bench.cpp linear_bench.cpp
  actuator_bench.cpp)
target_link_libraries(isa-bench PRIVATE isa_cvode_reference isa::plant isa::control isa::loop
                      isa::service_config
                      benchmark::benchmark)
target_compile_definitions(isa-bench PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS isa-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
