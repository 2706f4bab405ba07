# isa-sim: offline closed-loop experiments and the simulation study (issue 5).
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# src/study/: the experiment table, its execution, the CSVs, the summary with its verdicts,
# and the report rendered from the summary.
add_library(isa_sim
  src/metrics.cpp
  src/scenario.cpp
  src/runner.cpp
  src/stimulus.cpp
  src/streamed_loop.cpp
  src/parallel.cpp
  src/plots.cpp
  src/study/paper.cpp
  src/study/experiments.cpp
  src/study/execution.cpp
  src/study/linear_check.cpp
  src/study/csv.cpp
  src/study/summary.cpp
  src/study/verdicts.cpp
  src/study/report.cpp
  src/study/study.cpp)
add_library(isa::sim ALIAS isa_sim)
target_include_directories(isa_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isa_sim PUBLIC isa::loop isa::config isa::control isa::plant isa::signal yaml-cpp Eigen3::Eigen Threads::Threads
  nlohmann_json::nlohmann_json)
# The source revision of the build (top-level CMakeLists.txt, configure time) for the report.
target_compile_definitions(isa_sim PRIVATE
  ISA_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  ISA_SIM_INSTALL_DATADIR="${ISA_INSTALL_DATADIR}"
  ISA_GIT_REVISION="${ISA_GIT_REVISION}")

add_executable(isa-sim main.cpp)
target_link_libraries(isa-sim PRIVATE isa::sim CLI11::CLI11)
install(TARGETS isa-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS plot_study.py DESTINATION ${CMAKE_INSTALL_DATADIR}/isa-service)
