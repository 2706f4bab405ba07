# isa-sim: offline closed-loop experiments and the simulation study (issue 5).
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_library(isa_sim
  src/metrics.cpp
  src/scenario.cpp
  src/runner.cpp
  src/parallel.cpp
  src/study.cpp)
add_library(isa::sim ALIAS isa_sim)
target_include_directories(isa_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isa_sim PUBLIC isa::control isa::plant yaml-cpp Eigen3::Eigen Threads::Threads)
target_compile_definitions(isa_sim PRIVATE
  ISA_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  ISA_SIM_INSTALL_DATADIR="${ISA_INSTALL_DATADIR}")

add_executable(isa-sim main.cpp)
target_link_libraries(isa-sim PRIVATE isa::sim CLI11::CLI11)
install(TARGETS isa-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS plot_study.py DESTINATION ${CMAKE_INSTALL_DATADIR}/isa-service)
