add_subdirectory(control)
add_subdirectory(state_machine)
add_subdirectory(config)
add_subdirectory(rt)
