# The isa-service configuration file: types, strict YAML loading, the sample file.
add_library(isa_service_config STATIC src/service_config.cpp)
add_library(isa::service_config ALIAS isa_service_config)
target_include_directories(isa_service_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isa_service_config PUBLIC isa::control isa::plant)
