# isa-record: the logging client. isa_record_core turns Telemetry and Status samples into CSV
# recordings (no DDS: tested without a network); the program feeds it from isa::client.
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The generated IDL types are all the core takes from isa::idl.
add_library(isa_record_core STATIC
  src/telemetry_csv.cpp
  src/sequence_tracker.cpp
  src/recording_file.cpp
  src/header_block.cpp
  src/actuator_recording.cpp
  src/recorder.cpp)
add_library(isa::record_core ALIAS isa_record_core)
target_include_directories(isa_record_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isa_record_core PUBLIC isa::idl)

add_executable(isa-record src/main.cpp)
target_link_libraries(isa-record PRIVATE isa_record_core isa::client CLI11::CLI11 Threads::Threads)
target_compile_definitions(isa-record PRIVATE
  ISA_VERSION="${PROJECT_VERSION}" ISA_GIT_REVISION="${ISA_GIT_REVISION}")
install(TARGETS isa-record RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS plot_recording.py DESTINATION ${CMAKE_INSTALL_BINDIR})
