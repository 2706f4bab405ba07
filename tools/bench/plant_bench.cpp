// isa-bench: what one control period of the simulated plant costs, against CVODE solving the
// same model (PlantModel::derivatives) for the same valve input at matching accuracy.
//
// At start-up it runs the aggressive scenario of the accuracy test (tools/reference: 0.5 s of
// full-range spool steps and a 40 Hz full-amplitude sine from mid-stroke, default parameters,
// 77 kg) once with SimulatedPlant and with CVODE at rtol 1e-10 (the reference), prints RK4's
// error against the reference, then sweeps CVODE's rtol over 1e-3 .. 1e-10 and picks the
// loosest one whose position and pressure errors are both no larger than RK4's: the
// "matching" tolerance. It is measured on every run, so it cannot go stale.
//
// Benchmarks (each iteration is one 100 us control period, replaying the scenario's commands
// from the start state and restarting the scenario, untimed, when it runs out):
//   BM_PlantPeriod                     SimulatedPlant::advance(), sensors on (Table 4 model)
//   BM_PlantPeriodCvode/matching/...   CvodeReference::advance() at the matching rtol
//   BM_PlantPeriodCvode/reference/...  the same at rtol 1e-10
//   ...Latency variants time every period on its own (steady_clock) and report its median,
//   99th percentile and maximum; their time is the sum of those periods (manual time).
// Counter rtf: simulated seconds per CPU second (per measured second for the Latency
// variants), i.e. iterations * 100 us / time; > 1 is faster than real time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "cvode_reference.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace {

using isa::plant::PlantParams;
using isa::plant::SimulatedPlant;
using isa::plant::StateVector;
using isa::reference::CvodeReference;
using isa::reference::TrajectoryError;

constexpr double kReferenceRtol = 1e-10;

struct Scenario {
  PlantParams params;
  std::vector<double> demands;
  std::vector<StateVector> reference;
  TrajectoryError rk4_error;
  double matching_rtol = kReferenceRtol;
  TrajectoryError matching_error;

  double period_s() const { return params.integration.control_period_s; }
};

Scenario& scenario() {
  static Scenario s;
  return s;
}

std::string format(const char* fmt, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

void print_error(const char* what, const TrajectoryError& e) {
  std::printf("  %-22s position %10.3f nm   pressure %10.1f Pa   velocity %8.4f mm/s\n", what,
              e.position_m * 1e9, e.pressure_Pa, e.velocity_m_s * 1e3);
}

void prepare(Scenario& s) {
  s.params = isa::plant::default_plant_params();
  s.demands = isa::reference::aggressive_spool_demands(s.params);
  s.reference = isa::reference::simulate_cvode(s.params, s.demands, kReferenceRtol);
  s.rk4_error = isa::reference::max_error(isa::reference::simulate_rk4(s.params, s.demands),
                                          s.reference, s.period_s());
  std::printf(
      "isa-bench: aggressive scenario, %zu periods (%.2f s), default parameters, "
      "%.0f kg, RK4 with %d substeps\n",
      s.demands.size(), static_cast<double>(s.demands.size()) * s.period_s(), s.params.load.mass_kg,
      s.params.integration.substeps);
  std::printf("errors against CVODE rtol %.0e (max over all periods):\n", kReferenceRtol);
  print_error("RK4 (SimulatedPlant)", s.rk4_error);
  bool found = false;
  for (int exponent = 3; exponent <= 10; ++exponent) {
    const double rtol = std::pow(10.0, -exponent);
    const std::string name = format("CVODE rtol %.0e", rtol);
    try {
      const TrajectoryError e = isa::reference::max_error(
          isa::reference::simulate_cvode(s.params, s.demands, rtol), s.reference, s.period_s());
      print_error(name.c_str(), e);
      const bool matches = e.finite && e.position_m <= s.rk4_error.position_m &&
                           e.pressure_Pa <= s.rk4_error.pressure_Pa;
      if (matches && !found) {
        found = true;
        s.matching_rtol = rtol;
        s.matching_error = e;
      }
    } catch (const std::exception& ex) {
      std::printf("  %-22s failed: %s\n", name.c_str(), ex.what());
    }
  }
  std::printf("matching CVODE rtol (loosest with both errors <= RK4's): %.0e\n\n", s.matching_rtol);
  benchmark::AddCustomContext("rk4_substeps", std::to_string(s.params.integration.substeps));
  benchmark::AddCustomContext("rk4_max_position_error_nm",
                              format("%.3f", s.rk4_error.position_m * 1e9));
  benchmark::AddCustomContext("rk4_max_pressure_error_Pa", format("%.1f", s.rk4_error.pressure_Pa));
  benchmark::AddCustomContext("cvode_matching_rtol", format("%.0e", s.matching_rtol));
  benchmark::AddCustomContext("cvode_matching_max_position_error_nm",
                              format("%.3f", s.matching_error.position_m * 1e9));
  benchmark::AddCustomContext("cvode_matching_max_pressure_error_Pa",
                              format("%.1f", s.matching_error.pressure_Pa));
}

// One control period per iteration, with `make` building the solver at the scenario start.
template <class Make>
void run_periods(benchmark::State& state, const Make& make, bool time_each_period) {
  const Scenario& s = scenario();
  auto solver = make();
  std::size_t k = 0;
  const auto restart_if_needed = [&] {
    if (k < s.demands.size()) return;
    state.PauseTiming();  // scenario over: start it again, untimed
    solver = make();
    k = 0;
    state.ResumeTiming();
  };
  isa::bench::time_updates(state, time_each_period, restart_if_needed, [&] {
    solver->apply_valve_command(s.demands[k++]);
    solver->advance();
  });
  benchmark::DoNotOptimize(solver->state());
  // rtf = iterations * period / (CPU time, or the measured time with UseManualTime).
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()) * s.period_s(),
                                             benchmark::Counter::kIsRate);
}

void register_benchmarks() {
  const Scenario& s = scenario();
  const auto periods = static_cast<benchmark::IterationCount>(s.demands.size());
  const auto make_rk4 = [] { return std::make_unique<SimulatedPlant>(scenario().params); };
  const auto make_cvode = [](double rtol) {
    return [rtol] { return std::make_unique<CvodeReference>(scenario().params, rtol); };
  };
  using isa::bench::configure;
  // RK4 takes ~10 ms per scenario pass: 10 passes per repetition; CVODE one pass.
  configure(
      benchmark::RegisterBenchmark(
          "BM_PlantPeriod", [make_rk4](benchmark::State& st) { run_periods(st, make_rk4, false); }),
      10 * periods, 10);
  configure(benchmark::RegisterBenchmark(
                "BM_PlantPeriodLatency",
                [make_rk4](benchmark::State& st) { run_periods(st, make_rk4, true); })
                ->UseManualTime(),
            10 * periods, 5);
  for (const bool matching : {true, false}) {
    const double rtol = matching ? s.matching_rtol : kReferenceRtol;
    const std::string name = std::string("BM_PlantPeriodCvode/") +
                             (matching ? "matching" : "reference") +
                             "/cvode_rtol:" + format("%.0e", rtol);
    const auto make = make_cvode(rtol);
    configure(benchmark::RegisterBenchmark(
                  name.c_str(), [make](benchmark::State& st) { run_periods(st, make, false); }),
              periods, matching ? 5 : 3);
    configure(
        benchmark::RegisterBenchmark((name + "/Latency").c_str(),
                                     [make](benchmark::State& st) { run_periods(st, make, true); })
            ->UseManualTime(),
        periods, 3);
  }
}

}  // namespace

namespace isa::bench {

void register_plant_benchmarks() {
  prepare(scenario());
  register_benchmarks();
}

}  // namespace isa::bench
