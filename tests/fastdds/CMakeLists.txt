# A Fast DDS 2.9 client of the frozen interface isa::v1 against the real isa-service (issue
# 10 item 7): its types are generated from idl/isa.idl by fastddsgen at build time. Needs the
# Debian packages libfastrtps-dev and fastddsgen (tools/setup.sh installs them);
# -DISA_FASTDDS_TEST=OFF builds without it.
option(ISA_FASTDDS_TEST "build and run the Fast DDS interoperability test" ON)
if(NOT ISA_FASTDDS_TEST)
  return()
endif()
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
find_program(FASTDDSGEN fastddsgen)
if(NOT fastrtps_FOUND OR NOT fastcdr_FOUND OR NOT FASTDDSGEN)
  message(FATAL_ERROR "The Fast DDS test needs libfastrtps-dev and fastddsgen (tools/setup.sh "
                      "installs them); configure with -DISA_FASTDDS_TEST=OFF to leave it out.")
endif()

set(generated ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen)
set(generated_files ${generated}/isa.cxx ${generated}/isa.h ${generated}/isaPubSubTypes.cxx
                    ${generated}/isaPubSubTypes.h)
add_custom_command(
  OUTPUT ${generated_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${generated}
  COMMAND ${FASTDDSGEN} -replace -d ${generated} ${PROJECT_SOURCE_DIR}/idl/isa.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/isa.idl
  COMMENT "fastddsgen: Fast DDS types from idl/isa.idl"
  VERBATIM)

# Generated code is not ours to warn about.
add_executable(isa-fastdds-client fastdds_client.cpp ${generated}/isa.cxx
                                  ${generated}/isaPubSubTypes.cxx)
target_include_directories(isa-fastdds-client PRIVATE ${generated})
target_link_libraries(isa-fastdds-client PRIVATE fastrtps fastcdr)
set_source_files_properties(${generated}/isa.cxx ${generated}/isaPubSubTypes.cxx
                            PROPERTIES COMPILE_OPTIONS "-w")

add_executable(isa_fastdds_tests fastdds_interop_test.cpp
                                 ${PROJECT_SOURCE_DIR}/tests/service_process/service_fixture.cpp)
target_include_directories(isa_fastdds_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/service_process)
target_link_libraries(isa_fastdds_tests PRIVATE isa_idl_test_support GTest::gtest_main)
target_compile_definitions(isa_fastdds_tests PRIVATE
  ISA_SERVICE_EXE="$<TARGET_FILE:isa-service>"
  ISA_FASTDDS_CLIENT_EXE="$<TARGET_FILE:isa-fastdds-client>"
  ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(isa_fastdds_tests isa-service isa-fastdds-client)
gtest_discover_tests(isa_fastdds_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 90)
