// isa-bench: one whole RT cycle of a hosted actuator, as isa-service runs it 10 000 times a
// second: the closed loop (isa/loop/closed_loop.hpp: commands, sensor frame, estimator,
// demand pipeline, controller selector (SMC), fault monitor, valve) and one period of the
// simulated plant, built from the sample service configuration as the daemon builds it.
// The actuator follows a 2 mm, 5 Hz sine (a SINE motion command) from the sample service
// configuration. Compare with BM_PlantPeriod in the same run: the difference is what the
// control side costs.
//   BM_ActuatorCycle         CPU time per cycle; counter rtf as for the plant
//   BM_ActuatorCycleLatency  each cycle timed on its own: p50_us, p99_us, max_us
// The sine runs on (duration 0) for as long as the benchmark does.
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

#include "bench_support.hpp"
#include "isa/loop/closed_loop.hpp"
#include "isa/plant/simulated_plant.hpp"
#include "isa/service/closed_loop_params.hpp"
#include "isa/service/service_config.hpp"

namespace {

using isa::bench::configure;
struct Running {
  isa::service::ServiceConfig config;
  std::unique_ptr<isa::plant::SimulatedPlant> plant;
  std::unique_ptr<isa::loop::ClosedLoop> loop;
  std::uint64_t cycle = 0;
  std::uint64_t epoch = 0;

  Running() {
    std::ifstream in(ISA_SOURCE_DIR "/service/service_config/isa-service.yaml");
    std::stringstream text;
    text << in.rdbuf();
    const std::string yaml =
        std::regex_replace(text.str(), std::regex("plant_parameters: default"),
                           "plant_parameters: " ISA_SOURCE_DIR "/plant/config/isa-plant.yaml");
    config = isa::service::parse_service_config(yaml, "isa-service.yaml", ".");
    const isa::service::ActuatorConfig& actuator = config.actuators.at(0);
    plant = std::make_unique<isa::plant::SimulatedPlant>(actuator.plant);
    plant->activate();
    loop = std::make_unique<isa::loop::ClosedLoop>(
        *plant, isa::service::closed_loop_params(actuator, config.rt));
    enter(isa::service::State::kDisabled);
    enter(isa::service::State::kHold);
    enter(isa::service::State::kActive);
    isa::motion::MotionSpec sine;
    sine.kind = isa::motion::MotionKind::kSine;
    sine.centre_position_m = 0.05;
    sine.amplitude_m = 0.002;
    sine.frequency_Hz = 5.0;
    loop->inbox().try_push(isa::loop::MotionCommand{sine, 1});
    for (int i = 0; i < 5000; ++i) step();  // through the fade-in
  }

  void enter(isa::service::State state) {
    loop->inbox().try_push(isa::loop::ModeCommand{state, ++epoch, 2.0});
    for (int i = 0; i < 100; ++i) step();
  }

  void step() {
    isa::rt::CycleInfo info;
    info.cycle = ++cycle;
    info.scheduled_ns = static_cast<std::int64_t>(cycle) * 100'000;
    benchmark::DoNotOptimize(loop->step(info));
  }
};

void run_cycles(benchmark::State& state, bool time_each) {
  Running running;
  isa::bench::time_updates(
      state, time_each, [] {}, [&] { running.step(); });
  // rtf = iterations * period / (CPU time, or the measured time with UseManualTime).
  state.counters["rtf"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * running.config.rt.period_s,
                         benchmark::Counter::kIsRate);
}

}  // namespace

void isa::bench::register_actuator_benchmarks() {
  // 20 000 cycles (2 s of the loop) per repetition.
  configure(benchmark::RegisterBenchmark("BM_ActuatorCycle",
                                         [](benchmark::State& st) { run_cycles(st, false); }),
            20'000, 10);
  configure(benchmark::RegisterBenchmark("BM_ActuatorCycleLatency",
                                         [](benchmark::State& st) { run_cycles(st, true); })
                ->UseManualTime(),
            20'000, 5);
}
