# isa-service: the daemon. One RT thread steps every hosted actuator (plant backend,
# estimator, demand shaper, SMC); non-RT threads own DDS (commands in, telemetry and status out).
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

add_library(isa_daemon STATIC
  src/actuator.cpp src/actuator_supervisor.cpp src/command_gate.cpp src/conflict_monitor.cpp
  src/qos_mismatch_monitor.cpp
  src/service.cpp
  src/telemetry_message.cpp src/tuning.cpp)
# The daemon's headers are its own (white-box tests add the folder themselves).
target_include_directories(isa_daemon PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(isa_daemon PUBLIC isa::loop isa::service_config isa::state_machine isa::control
                      isa::plant isa::rt isa::idl isa::supervision isa::motion spdlog::spdlog Threads::Threads)

target_compile_definitions(isa_daemon PRIVATE
  ISA_VERSION="${PROJECT_VERSION}" ISA_GIT_REVISION="${ISA_GIT_REVISION}")

add_executable(isa-service src/main.cpp)
target_link_libraries(isa-service PRIVATE isa_daemon CLI11::CLI11)
target_compile_definitions(isa-service PRIVATE
  ISA_VERSION="${PROJECT_VERSION}"
  ISA_INSTALL_DATADIR="${ISA_INSTALL_DATADIR}"
  ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS isa-service RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
