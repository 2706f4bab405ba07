// isa-bench, controller group: one full update of the sliding mode controller (state
// estimator + SMC law + gain inversion), replayed on a recorded closed-loop trace.
//
// At start-up the SMC runs closed loop on the simulated plant (Table 4 sensors, seeded noise,
// 77 kg) through four-pole (100 Hz) shaped steps of 4 and 30 mm in both directions; the
// sensor frames and demands are recorded, and the replay is checked to visit all six
// inversion regions. BM_SmcUpdate replays the frames in order, one update per iteration
// (the replay restarts, untimed, at the end of the trace); the Latency variant times each
// update and reports its median, 99th percentile and maximum. The Exact variants replay the
// same trace with SmcTuning::inversion = kExact (Eq. 35 solved instead of the six-region
// model of Eq. 36).
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"
#include "isa/control/linear_demand_filter.hpp"
#include "isa/control/sliding_mode_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::bench {
namespace {

using control::Demand;

// Steps of +/-4 mm and +/-30 mm through four 100 Hz poles, 0.15 s apart.
Demand demand_at(double t) {
  constexpr std::array<double, 5> kTargets = {0.050, 0.054, 0.050, 0.080, 0.050};
  constexpr double kHold_s = 0.15;
  const auto index =
      std::min<std::size_t>(static_cast<std::size_t>(t / kHold_s), kTargets.size() - 1);
  const double from = index == 0 ? kTargets[0] : kTargets[index - 1];
  return control::four_pole_step_response(t - static_cast<double>(index) * kHold_s, from,
                                          kTargets[index] - from, 100.0);
}

ControlTrace record() {
  ControlTrace t;
  t.params = plant::default_plant_params();
  t.params.sensors.noise_enabled = true;
  plant::SimulatedPlant plant(t.params, 0.050);
  const control::NominalModel model(plant::default_plant_params());
  control::StateEstimator estimator(model, control::StateEstimator::Params{});
  control::SlidingModeController smc(model, control::SmcTuning{});
  const double dt = plant.control_period_s();
  std::array<long, 7> regions{};
  for (long i = 0; i < std::lround(0.75 / dt); ++i) {
    const Demand d = demand_at(i * dt);
    t.frames.push_back(plant.sensor_frame());
    t.demands.push_back(d);
    const control::SmcOutput out =
        smc.step(plant.sensor_frame(), estimator.step(plant.sensor_frame(), dt), d, dt);
    ++regions[static_cast<std::size_t>(out.inversion_region)];
    plant.apply_valve_command(out.spool_demand_m);
    plant.advance();
  }
  std::printf("isa-bench: SMC trace, %zu updates; inversion regions visited (1..6):",
              t.frames.size());
  for (int r = 1; r <= 6; ++r) std::printf(" %ld", regions[static_cast<std::size_t>(r)]);
  std::printf("\n");
  for (int r = 1; r <= 6; ++r) {
    if (regions[static_cast<std::size_t>(r)] == 0)
      throw std::runtime_error("SMC trace misses an inversion region");
  }
  return t;
}

void run_updates(benchmark::State& state, bool time_each, control::GainInversionKind inversion) {
  const ControlTrace& t = control_trace();
  const control::NominalModel model(plant::default_plant_params());
  control::StateEstimator estimator(model, control::StateEstimator::Params{});
  control::SmcTuning tuning;
  tuning.inversion = inversion;
  control::SlidingModeController smc(model, tuning);
  const double dt = t.params.integration.control_period_s;
  std::size_t k = 0;
  double sink = 0.0;
  const auto restart_if_needed = [&] {
    if (k < t.frames.size()) return;
    state.PauseTiming();  // trace over: start it again, untimed
    estimator.reset(t.frames.front());
    smc.reset(t.demands.front());
    k = 0;
    state.ResumeTiming();
  };
  time_updates(state, time_each, restart_if_needed, [&] {
    const control::StateEstimate estimate = estimator.step(t.frames[k], dt);
    sink += smc.step(t.frames[k], estimate, t.demands[k], dt).spool_demand_m;
    ++k;
  });
  benchmark::DoNotOptimize(sink);
}

}  // namespace

const ControlTrace& control_trace() {
  static const ControlTrace trace = record();
  return trace;
}

void register_control_benchmarks() {
  const auto updates = static_cast<benchmark::IterationCount>(control_trace().frames.size());
  using control::GainInversionKind;
  for (const auto& [suffix, inversion] : {std::pair{"", GainInversionKind::kPiecewise},
                                          std::pair{"Exact", GainInversionKind::kExact}}) {
    const std::string name = std::string("BM_SmcUpdate") + suffix;
    const std::string latency = name + "Latency";
    configure(
        benchmark::RegisterBenchmark(
            name.c_str(), [inversion](benchmark::State& s) { run_updates(s, false, inversion); }),
        4 * updates, 10);
    configure(
        benchmark::RegisterBenchmark(
            latency.c_str(), [inversion](benchmark::State& s) { run_updates(s, true, inversion); })
            ->UseManualTime(),
        4 * updates, 5);
  }
}

}  // namespace isa::bench
