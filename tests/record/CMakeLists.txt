# isa-record tests: the recorder core with simulated time, and the real isa-record process on
# a private loopback domain (domains 161..190) against a publisher in the test.
add_executable(isa_record_tests
  recording_parser.cpp
  telemetry_csv_test.cpp
  sequence_tracker_test.cpp
  recorder_test.cpp
  record_process_test.cpp
  plot_script_test.cpp
  ../control/allocation_counter.cpp)
# isa::signal: the plot script's step metrics are checked against the C++ ones.
target_link_libraries(isa_record_tests PRIVATE isa_record_core isa::signal isa_idl_test_support
                      GTest::gtest_main)
target_compile_definitions(isa_record_tests PRIVATE
  ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISA_RECORD_EXE="$<TARGET_FILE:isa-record>")
add_dependencies(isa_record_tests isa-record)
gtest_discover_tests(isa_record_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# isa-record with the real isa-service (built for it).
add_executable(isa_record_service_tests record_service_test.cpp recording_parser.cpp)
target_link_libraries(isa_record_service_tests PRIVATE isa_idl_test_support GTest::gtest_main)
target_compile_definitions(isa_record_service_tests PRIVATE
  ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISA_RECORD_EXE="$<TARGET_FILE:isa-record>"
  ISA_SERVICE_EXE="$<TARGET_FILE:isa-service>"
  ISA_VERSION="${PROJECT_VERSION}"
  ISA_GIT_REVISION="${ISA_GIT_REVISION}")
add_dependencies(isa_record_service_tests isa-record isa-service)
gtest_discover_tests(isa_record_service_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 90)
