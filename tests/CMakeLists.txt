find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(isa_plant_tests
  plant/parameter_file_test.cpp
  plant/spool_land_test.cpp
  plant/plant_physics_test.cpp
  plant/sensor_model_test.cpp
  plant/spool_dynamics_test.cpp
  plant/simulated_backend_test.cpp
  plant/fault_injecting_backend_test.cpp
  control/allocation_counter.cpp)
target_include_directories(isa_plant_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/control)
target_link_libraries(isa_plant_tests PRIVATE isa::plant GTest::gtest_main)
target_compile_definitions(isa_plant_tests PRIVATE ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_plant_tests DISCOVERY_TIMEOUT 30)

add_executable(isa_reference_solver_tests plant/reference_solver_test.cpp)
target_link_libraries(isa_reference_solver_tests PRIVATE isa_cvode_reference GTest::gtest_main)
gtest_discover_tests(isa_reference_solver_tests DISCOVERY_TIMEOUT 30)
add_subdirectory(config)
add_subdirectory(idl)
add_subdirectory(control)
add_subdirectory(service)
add_subdirectory(service_process)
add_subdirectory(rt)
add_subdirectory(sim)
add_subdirectory(signal)
add_subdirectory(motion)
add_subdirectory(supervision)
add_subdirectory(client)
add_subdirectory(record)
add_subdirectory(daemon)
add_subdirectory(loop)
add_subdirectory(fastdds)
