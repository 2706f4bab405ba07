cmake_minimum_required(VERSION 3.25)
# C is enabled for Cyclone DDS's generated type code (idlc emits C).
project(isa_service VERSION 0.1.0 DESCRIPTION "Real-time networked motion control for the Moog ISA"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Portable code generation only (no -march=native): results must not depend on the machine.
add_compile_options(-Wall -Wextra -Wpedantic)

option(ISA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ISA_BUILD_BENCHMARKS "Build isa-bench (Google Benchmark)" ON)

include(GNUInstallDirs)
include(cmake/IsaLibrary.cmake)
# Where the programs look for their installed default configuration files.
set(ISA_INSTALL_DATADIR "${CMAKE_INSTALL_FULL_DATADIR}/isa-service")
# The source revision, for the provenance the service publishes (Status.git_revision) and
# recordings carry. Taken at configure time: re-run cmake to refresh it.
execute_process(COMMAND git describe --always --dirty
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE ISA_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE isa_git_result)
if(NOT isa_git_result EQUAL 0 OR ISA_GIT_REVISION STREQUAL "")
  set(ISA_GIT_REVISION "unknown")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

add_subdirectory(idl)
add_subdirectory(plant)
add_subdirectory(service)
add_subdirectory(client)
add_subdirectory(tools)
if(ISA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# CMake package config, so users can find_package(isa_service) and link isa::plant.
include(CMakePackageConfigHelpers)
install(EXPORT isa_serviceTargets NAMESPACE isa:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isa_service)
configure_package_config_file(cmake/isa_serviceConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/isa_serviceConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isa_service)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/isa_serviceConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isa_serviceConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/isa_serviceConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isa_service)
