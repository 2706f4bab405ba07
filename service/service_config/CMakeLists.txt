# The isa-service configuration file: types, strict YAML loading; the sample isa-service.yaml.
isa_add_library(service_config SOURCES src/service_config.cpp src/closed_loop_params.cpp
                LINK isa::loop isa::config isa::control isa::plant isa::motion isa::rt
                     isa::supervision)
install(FILES isa-service.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/isa-service)
