// Helpers shared by isa-bench's benchmark groups: statistics and the common registration.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "isa/control/demand.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::bench {

inline double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  const auto n = static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n), values.end());
  return values[n];
}

inline double min_of(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}
inline double max_of(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

// Fixed iterations and repetitions, aggregates only (median, mean, stddev, min, max), in us.
inline benchmark::internal::Benchmark* configure(benchmark::internal::Benchmark* b,
                                                 benchmark::IterationCount iterations,
                                                 int repetitions) {
  return b->Iterations(iterations)
      ->Repetitions(repetitions)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("min", min_of)
      ->ComputeStatistics("max", max_of)
      ->Unit(benchmark::kMicrosecond);
}

// Records per-iteration durations for p50/p99/max counters (the Latency variants).
class LatencyRecorder {
 public:
  explicit LatencyRecorder(benchmark::State& state) {
    seconds_.reserve(static_cast<std::size_t>(state.max_iterations));
  }
  void add(double seconds) { seconds_.push_back(seconds); }
  void report(benchmark::State& state) const {
    state.counters["p50_us"] = percentile(seconds_, 0.50) * 1e6;
    state.counters["p99_us"] = percentile(seconds_, 0.99) * 1e6;
    state.counters["max_us"] = seconds_.empty() ? 0.0 : max_of(seconds_) * 1e6;
  }

 private:
  std::vector<double> seconds_;
};

// The benchmark loop shared by every group: `restart_if_needed()` runs first in each
// iteration, untimed (it pauses the timer itself when it has work); `update()` is the measured
// work, timed per call for the Latency variants (time_each, with UseManualTime).
template <class Restart, class Update>
void time_updates(benchmark::State& state, bool time_each, Restart&& restart_if_needed,
                  Update&& update) {
  LatencyRecorder latency(state);
  for (auto _ : state) {
    restart_if_needed();
    if (time_each) {
      const auto start = std::chrono::steady_clock::now();
      update();
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      state.SetIterationTime(seconds);
      latency.add(seconds);
    } else {
      update();
    }
  }
  if (time_each) latency.report(state);
}

// The closed-loop trace every controller benchmark replays: the SMC on the simulated plant
// (Table 4 sensors, seeded noise, 77 kg) through shaped steps of 4 and 30 mm both ways,
// visiting all six inversion regions (control_bench.cpp). Recorded once, on first use.
struct ControlTrace {
  plant::PlantParams params;
  std::vector<plant::SensorFrame> frames;
  std::vector<control::Demand> demands;
};
const ControlTrace& control_trace();

// Benchmark groups, each preparing its data and registering its benchmarks (main.cpp).
void register_plant_benchmarks();
void register_control_benchmarks();
void register_actuator_benchmarks();

}  // namespace isa::bench
