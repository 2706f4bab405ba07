# DDS tests: in-process participants on a private loopback domain (see loopback.hpp).
add_executable(isa_idl_tests
  loopback.cpp
  dds_test.cpp
  qos_test.cpp
  mirror_test.cpp)
target_link_libraries(isa_idl_tests PRIVATE isa::idl isa::state_machine isa::control GTest::gtest_main)
target_compile_definitions(isa_idl_tests PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_idl_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 30)
