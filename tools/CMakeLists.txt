add_subdirectory(demo)
if(ISA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
