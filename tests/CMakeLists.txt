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

# CVODE reference solution of the plant (tests/support), shared with isa-bench. tools/ is
# configured before tests/, so with benchmarks on tools/bench/CMakeLists.txt has defined it
# already, with this same block (keep the two identical). SUNDIALS is found by library name:
# its CMake package config drags in Trilinos and friends.
if(NOT TARGET isa_cvode_reference)
  find_path(ISA_SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
  set(ISA_SUNDIALS_LIBRARIES "")
  foreach(lib sundials_cvode sundials_nvecserial sundials_sunlinsoldense sundials_sunmatrixdense)
    find_library(ISA_${lib}_LIBRARY ${lib} REQUIRED)
    list(APPEND ISA_SUNDIALS_LIBRARIES ${ISA_${lib}_LIBRARY})
  endforeach()
  add_library(isa_cvode_reference STATIC ${PROJECT_SOURCE_DIR}/tests/support/cvode_reference.cpp)
  target_include_directories(isa_cvode_reference PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
  target_include_directories(isa_cvode_reference SYSTEM PRIVATE ${ISA_SUNDIALS_INCLUDE_DIR})
  target_link_libraries(isa_cvode_reference PUBLIC isa::plant PRIVATE ${ISA_SUNDIALS_LIBRARIES})
endif()

add_executable(isa_reference_solver_tests plant/reference_solver_test.cpp)
target_link_libraries(isa_reference_solver_tests PRIVATE isa_cvode_reference GTest::gtest_main)
gtest_discover_tests(isa_reference_solver_tests DISCOVERY_TIMEOUT 30)
