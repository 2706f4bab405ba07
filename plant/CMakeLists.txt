add_library(isa_plant
  src/field_visitor.cpp
  src/yaml_loader.cpp
  src/parameters.cpp
  src/parameter_file.cpp
  src/spool_land.cpp
  src/friction.cpp
  src/spool_dynamics.cpp
  src/plant_model.cpp
  src/transport_delay.cpp
  src/sensor_model.cpp
  src/simulated_plant.cpp)
add_library(isa::plant ALIAS isa_plant)
set_target_properties(isa_plant PROPERTIES EXPORT_NAME plant OUTPUT_NAME isa_plant)
target_include_directories(isa_plant PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(isa_plant PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_definitions(isa_plant PRIVATE
  ISA_INSTALL_DATADIR="${ISA_INSTALL_DATADIR}"
  ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

install(TARGETS isa_plant EXPORT isa_serviceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES config/isa-plant.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/isa-service)
