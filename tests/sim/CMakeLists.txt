# isa-sim: metrics on analytic signals, scenario files, the sweep map, and the quick study.
add_executable(isa_sim_tests metrics_test.cpp parallel_test.cpp scenario_test.cpp)
target_link_libraries(isa_sim_tests PRIVATE isa::sim GTest::gtest_main)
gtest_discover_tests(isa_sim_tests DISCOVERY_TIMEOUT 30)

# The reduced study, as CI runs it, and its claims checked with margin (check_study.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME isa_sim_quick_study
    COMMAND ${CMAKE_COMMAND} -E env ISA_SIM_WORKERS=2
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_study.py
            --isa-sim $<TARGET_FILE:isa-sim> --out ${CMAKE_CURRENT_BINARY_DIR}/quick-study)
  set_tests_properties(isa_sim_quick_study PROPERTIES TIMEOUT 300)
  # A parameter that breaks a claim must make the report say so: with the reference's 0.3 ms
  # valve delay the lambda limit falls below the paper's 50-55 Hz.
  add_test(NAME isa_sim_quick_study_broken_claim
    COMMAND ${CMAKE_COMMAND} -E env ISA_SIM_WORKERS=2
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_study.py
            --isa-sim $<TARGET_FILE:isa-sim> --out ${CMAKE_CURRENT_BINARY_DIR}/quick-study-0.3ms
            --set-valve-delay 0.3e-3 --expect "lambda_limit=not reproduced")
  set_tests_properties(isa_sim_quick_study_broken_claim PROPERTIES TIMEOUT 300)
endif()
