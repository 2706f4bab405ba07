# DDS tests: in-process participants on a private loopback domain (see loopback.hpp).
# The loopback helpers are shared with the service process tests.
add_library(isa_idl_test_support STATIC loopback.cpp)
target_include_directories(isa_idl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isa_idl_test_support PUBLIC isa::idl)
target_compile_definitions(isa_idl_test_support PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(isa_idl_tests
  dds_test.cpp
  qos_test.cpp)
target_link_libraries(isa_idl_tests PRIVATE isa_idl_test_support GTest::gtest_main)
target_compile_definitions(isa_idl_tests PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_idl_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 30)
