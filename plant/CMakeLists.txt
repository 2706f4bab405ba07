# The ISA plant model: parameters (loaded through isa::config), valve, lands, chambers,
# friction, load, sensors, the simulated backend and the fault-injecting test backend.
isa_add_library(plant
  SOURCES
    src/parameters.cpp
    src/parameter_file.cpp
    src/spool_land.cpp
    src/friction.cpp
    src/spool_dynamics.cpp
    src/plant_model.cpp
    src/transport_delay.cpp
    src/sensor_model.cpp
    src/simulated_plant.cpp
    src/fault_injecting_backend.cpp
  LINK Eigen3::Eigen isa::config)
target_compile_definitions(isa_plant PRIVATE
  ISA_INSTALL_DATADIR="${ISA_INSTALL_DATADIR}"
  ISA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(FILES config/isa-plant.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/isa-service)
