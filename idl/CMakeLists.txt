# The DDS topic types (isa.idl: v1, frozen; isa_v2.idl: v2, in development; compiled by Cyclone's idlc to C), the one QoS table per topic
# and a thin C++ RAII layer over the Cyclone C API: library isa_idl (alias isa::idl).
find_package(CycloneDDS 0.10 REQUIRED)

# @final is written on every type; the default only guards a type that forgets it.
idlc_generate(TARGET isa_idl_generated FILES isa.idl isa_v2.idl DEFAULT_EXTENSIBILITY final)
# The generated INTERFACE target carries isa.c as a usage requirement: compile it once, here,
# as C (the project enables C for it), rather than in every consumer.
get_target_property(isa_idl_generated_sources isa_idl_generated INTERFACE_SOURCES)

add_library(isa_idl STATIC ${isa_idl_generated_sources})
add_library(isa::idl ALIAS isa_idl)
target_include_directories(isa_idl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(isa_idl PUBLIC CycloneDDS::ddsc)
target_compile_features(isa_idl PUBLIC cxx_std_20)
target_sources(isa_idl PRIVATE src/qos.cpp src/dds.cpp src/v1_compat.cpp)

# Installed and exported: the client library (isa::client) links it publicly.
set_target_properties(isa_idl PROPERTIES EXPORT_NAME idl)
install(TARGETS isa_idl EXPORT isa_serviceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isa.h ${CMAKE_CURRENT_BINARY_DIR}/isa_v2.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The single-host loopback Cyclone configuration (quick start, tests; see idl/README.md).
install(FILES config/cyclonedds-loopback.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/isa-service)
