find_package(CLI11 REQUIRED)
add_executable(isa-plant-demo plant_demo.cpp)
target_link_libraries(isa-plant-demo PRIVATE isa::plant CLI11::CLI11)
install(TARGETS isa-plant-demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
