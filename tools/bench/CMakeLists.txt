# isa-bench: the simulated plant's cost per control period against CVODE on the same model,
# and the controllers' update cost on a recorded closed-loop trace.
find_package(benchmark REQUIRED)
add_executable(isa-bench main.cpp plant_bench.cpp control_bench.cpp linear_bench.cpp)
target_link_libraries(isa-bench PRIVATE isa_cvode_reference isa::plant isa::control benchmark::benchmark)
install(TARGETS isa-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
