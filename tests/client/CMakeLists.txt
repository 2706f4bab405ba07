# Client library and isactl tests: the parts that need no service (text, argument
# conversions, step analysis; request/result matching and the streams against an in-process
# fake service on loopback), then end to end against the real isa-service and isactl.
add_executable(isa_client_tests
  text_test.cpp
  arguments_test.cpp
  step_response_test.cpp
  fake_service.cpp
  requests_test.cpp
  streams_test.cpp
  process.cpp
  end_to_end_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/control/allocation_counter.cpp)
target_include_directories(isa_client_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/control ${PROJECT_SOURCE_DIR}/client/lib/src)
# util: forkpty, to run isactl watch on a pseudo-terminal.
target_link_libraries(isa_client_tests PRIVATE isactl_core isa::client isa_idl_test_support
                      GTest::gtest_main util)
target_compile_definitions(isa_client_tests PRIVATE
  ISA_SERVICE_EXE="$<TARGET_FILE:isa-service>"
  ISACTL_EXE="$<TARGET_FILE:isactl>"
  ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(isa_client_tests isa-service isactl)
gtest_discover_tests(isa_client_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# Layering: no client target links the plant, the controllers, the study or the motion code,
# directly or transitively (the target graph of this build tree, cmake --graphviz).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME isa_client_link_layers
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_client_links.py
            --cmake ${CMAKE_COMMAND} --source-dir ${PROJECT_SOURCE_DIR}
            --out ${CMAKE_CURRENT_BINARY_DIR}/link-graph)
endif()
