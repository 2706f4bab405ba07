// isa-bench, linear control and demand shaping group: one update of the linear controller
// (state estimator + proportional plus acceleration law with dual gain compensation) replayed
// on the same recorded closed-loop trace as the SMC's (control_trace()), and one update of the
// constrained trajectory generator (10 Zanasi-Morselli sub-steps with switch location, Table 6
// limits, 200 Hz series filter) over moves of 80, 30 and 1 mm and holds, with and without switch
// location.
//
// Registered at static initialisation. The Latency variants time each update and report
// its median, 99th percentile and maximum.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/control/trajectory_generator.hpp"

namespace isa::bench {
namespace {

// Times `update` once per iteration, or each update for the Latency variants.
template <typename F>
void run(benchmark::State& state, bool time_each, F&& update) {
  time_updates(
      state, time_each, [] {}, update);
}

void linear_updates(benchmark::State& state, bool time_each) {
  const ControlTrace& t = control_trace();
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
  const auto linear_iterations = static_cast<benchmark::IterationCount>(4 * 7500);  // 4 passes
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
