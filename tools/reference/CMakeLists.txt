# CVODE reference solution of the plant: the accuracy test's reference and isa-bench's
# baseline. SUNDIALS is found by library name: its CMake package config drags in Trilinos.
find_path(ISA_SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
set(ISA_SUNDIALS_LIBRARIES "")
foreach(lib sundials_cvode sundials_nvecserial sundials_sunlinsoldense sundials_sunmatrixdense)
  find_library(ISA_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND ISA_SUNDIALS_LIBRARIES ${ISA_${lib}_LIBRARY})
endforeach()
add_library(isa_cvode_reference STATIC cvode_reference.cpp)
target_include_directories(isa_cvode_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(isa_cvode_reference SYSTEM PRIVATE ${ISA_SUNDIALS_INCLUDE_DIR})
target_link_libraries(isa_cvode_reference PUBLIC isa::plant PRIVATE ${ISA_SUNDIALS_LIBRARIES})
