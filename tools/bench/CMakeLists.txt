# isa-bench: the simulated plant's cost per control period against CVODE on the same model.
find_package(benchmark REQUIRED)

# CVODE reference solution of the plant (tests/support), shared with the accuracy test. tools/
# is configured before tests/, so it is defined here; tests/CMakeLists.txt has the same block
# for builds without benchmarks (keep the two identical). SUNDIALS is found by library name:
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

add_executable(isa-bench plant_bench.cpp)
target_link_libraries(isa-bench PRIVATE isa_cvode_reference isa::plant benchmark::benchmark)
install(TARGETS isa-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
