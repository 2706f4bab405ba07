# isa-bench: the simulated plant's cost per control period against CVODE on the same model.
find_package(benchmark REQUIRED)

add_executable(isa-bench plant_bench.cpp)
target_link_libraries(isa-bench PRIVATE isa_cvode_reference isa::plant benchmark::benchmark)
install(TARGETS isa-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
