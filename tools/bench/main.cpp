// isa-bench: Google Benchmark program. Each group prepares its inputs (scenarios, recorded
// traces) and prints what they are before registering its benchmarks.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>

#include "bench_support.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    isa::bench::register_plant_benchmarks();
    isa::bench::register_control_benchmarks();
    isa::bench::register_actuator_benchmarks();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isa-bench: %s\n", e.what());
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
