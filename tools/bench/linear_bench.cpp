// isa-bench, linear control and demand shaping group: one update of the linear controller
// (state estimator + proportional plus acceleration law with dual gain compensation) replayed
// on a recorded closed-loop trace, and one update of the constrained trajectory generator
// (10 Zanasi-Morselli sub-steps with switch location, Table 6 limits, 200 Hz series filter)
// over moves of 80, 30 and 1 mm and holds, with and without switch location.
//
// Registered at static initialisation (no change to main.cpp): the trace is recorded on the
// first run of a benchmark that needs it. The Latency variants time each update and report
// its median, 99th percentile and maximum.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/control/trajectory_generator.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::bench {
namespace {

using control::Demand;

struct LinearTrace {
  plant::PlantParams params;
  std::vector<plant::SensorFrame> frames;
  std::vector<Demand> demands;
};

// Raw setpoint steps of +/-4 mm and +/-30 mm, 0.15 s apart.
double setpoint_at(double t) {
  constexpr std::array<double, 5> kTargets = {0.050, 0.054, 0.050, 0.080, 0.050};
  const auto index = std::min<std::size_t>(static_cast<std::size_t>(t / 0.15), kTargets.size() - 1);
  return kTargets[index];
}

const LinearTrace& linear_trace() {
  static const LinearTrace trace = [] {
    LinearTrace t;
    t.params = plant::default_plant_params();
    t.params.sensors.noise_enabled = true;
    plant::SimulatedPlant plant(t.params, 0.050);
    const control::NominalModel model(plant::default_plant_params());
    control::StateEstimator estimator(model, control::StateEstimator::Params{});
    control::LinearController linear(model, control::LinearTuning{});
    const double dt = plant.control_period_s();
    long dual_gain = 0;
    for (long i = 0; i < std::lround(0.75 / dt); ++i) {
      const Demand d{setpoint_at(static_cast<double>(i) * dt), 0.0, 0.0, 0.0};
      t.frames.push_back(plant.sensor_frame());
      t.demands.push_back(d);
      const control::LinearOutput out =
          linear.step(plant.sensor_frame(), estimator.step(plant.sensor_frame(), dt), d, dt);
      dual_gain += out.dual_gain_region ? 1 : 0;
      plant.apply_valve_command(out.spool_demand_m);
      plant.advance();
    }
    std::printf("isa-bench: linear controller trace, %zu updates, %ld in the dual-gain region\n",
                t.frames.size(), dual_gain);
    return t;
  }();
  return trace;
}

// Times `update` once per iteration, or each update for the Latency variants.
template <typename F>
void run(benchmark::State& state, bool time_each, F&& update) {
  time_updates(
      state, time_each, [] {}, update);
}

void linear_updates(benchmark::State& state, bool time_each) {
  const LinearTrace& t = linear_trace();
  const control::NominalModel model(plant::default_plant_params());
  control::StateEstimator estimator(model, control::StateEstimator::Params{});
  control::LinearController linear(model, control::LinearTuning{});
  const double dt = t.params.integration.control_period_s;
  std::size_t k = 0;
  double sink = 0.0;
  run(state, time_each, [&] {
    if (k == t.frames.size()) {  // the trace restarts (one reset: negligible)
      estimator.reset(t.frames.front());
      k = 0;
    }
    const control::StateEstimate estimate = estimator.step(t.frames[k], dt);
    sink += linear.step(t.frames[k], estimate, t.demands[k], dt).spool_demand_m;
    ++k;
  });
  benchmark::DoNotOptimize(sink);
}

// Targets of the trajectory replay, each held 0.3 s: 80, 30 and 1 mm moves and holds.
constexpr std::array<double, 6> kTrajectoryTargets = {0.010, 0.090, 0.060, 0.061, 0.060, 0.010};
constexpr long kTicksPerTarget = 3000;

void trajectory_updates(benchmark::State& state, bool time_each, int refinement) {
  const control::NominalModel model(plant::default_plant_params());
  control::ConstrainedTrajectoryGenerator::Params params;
  params.switch_refinement_iterations = refinement;
  control::ConstrainedTrajectoryGenerator generator(model, params);
  generator.reset(kTrajectoryTargets.front());
  const long cycle = kTicksPerTarget * static_cast<long>(kTrajectoryTargets.size());
  long k = 0;
  double sink = 0.0;
  run(state, time_each, [&] {
    const double target =
        kTrajectoryTargets[static_cast<std::size_t>((k % cycle) / kTicksPerTarget)];
    sink += generator.step(target, 200e5, 1e5, 1e-4).demand.position_m;
    ++k;
  });
  benchmark::DoNotOptimize(sink);
}

const bool registered = [] {
  const auto linear_iterations = static_cast<benchmark::IterationCount>(4 * 7500);
  configure(benchmark::RegisterBenchmark("BM_LinearUpdate",
                                         [](benchmark::State& s) { linear_updates(s, false); }),
            linear_iterations, 10);
  configure(benchmark::RegisterBenchmark("BM_LinearUpdateLatency",
                                         [](benchmark::State& s) { linear_updates(s, true); })
                ->UseManualTime(),
            linear_iterations, 5);
  const auto trajectory_iterations =
      static_cast<benchmark::IterationCount>(kTicksPerTarget * kTrajectoryTargets.size());
  for (const int refinement : {control::ZanasiMorselliGenerator::kDefaultSwitchRefinement, 0}) {
    const std::string suffix = refinement == 0 ? "/plain" : "/located";
    configure(benchmark::RegisterBenchmark(
                  ("BM_TrajectoryUpdate" + suffix).c_str(),
                  [refinement](benchmark::State& s) { trajectory_updates(s, false, refinement); }),
              trajectory_iterations, 10);
    configure(benchmark::RegisterBenchmark(
                  ("BM_TrajectoryUpdateLatency" + suffix).c_str(),
                  [refinement](benchmark::State& s) { trajectory_updates(s, true, refinement); })
                  ->UseManualTime(),
              trajectory_iterations, 5);
  }
  return true;
}();

}  // namespace
}  // namespace isa::bench
