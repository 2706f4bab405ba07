find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(isa_plant_tests
  plant/parameter_file_test.cpp
  plant/spool_land_test.cpp
  plant/plant_physics_test.cpp
  plant/sensor_model_test.cpp)
target_link_libraries(isa_plant_tests PRIVATE isa::plant GTest::gtest_main)
target_compile_definitions(isa_plant_tests PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_plant_tests DISCOVERY_TIMEOUT 30)
