# Controllers, estimators and demand shaping: pure functions of (sensor frame, demand, tuning).
# No threads, no DDS, no clocks.
add_library(isa_control
  src/nominal_model.cpp
  src/state_estimator.cpp
  src/gain_inversion.cpp
  src/boundary_layer.cpp
  src/smc_tuning.cpp
  src/sliding_mode_controller.cpp
  src/linear_controller.cpp
  src/linear_demand_filter.cpp
  src/trajectory_generator.cpp
  src/demand_shaper.cpp
  src/controller_selector.cpp)
add_library(isa::control ALIAS isa_control)
set_target_properties(isa_control PROPERTIES EXPORT_NAME control OUTPUT_NAME isa_control)
target_include_directories(isa_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(isa_control PUBLIC isa::plant)

install(TARGETS isa_control EXPORT isa_serviceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
