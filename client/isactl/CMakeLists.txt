# isactl: the command-line client, on isa::client. isactl_core holds everything but main() so
# the tests can check its argument conversions and step-response analysis.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # --json output (Debian nlohmann-json3-dev)

add_library(isactl_core STATIC
  src/arguments.cpp
  src/json.cpp
  src/output.cpp
  src/step_parser.cpp
  src/step_response.cpp
  src/commands.cpp
  src/motion_commands.cpp
  src/watch.cpp)
target_include_directories(isactl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# isa::signal for the step metrics and the sweep's bandwidth (a leaf library: no plant, no
# controllers; ctest -R isa_client_link_layers checks that no client target links those).
target_link_libraries(isactl_core PUBLIC isa::client isa::signal CLI11::CLI11
                      nlohmann_json::nlohmann_json)

add_executable(isactl src/main.cpp)
target_link_libraries(isactl PRIVATE isactl_core)
install(TARGETS isactl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
