// A closed loop on the simulated plant, built from the shipped service configuration as the
// daemon builds it, stepped in simulated time (no threads, no DDS).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isa/loop/closed_loop.hpp"
#include "isa/plant/fault_injecting_backend.hpp"
#include "isa/plant/simulated_plant.hpp"
#include "isa/service/closed_loop_params.hpp"
#include "isa/service/service_config.hpp"
#include "sample_config.hpp"

namespace isa::loop::testing {

inline constexpr std::int64_t kPeriod_ns = 100'000;

// Faults to inject between the loop and the plant (plant::FaultInjectingBackend).
struct Injection {
  std::vector<plant::ScriptedFault> script;
  plant::FaultInjectingBackend::Params random;
};

class LoopFixture {
 public:
  // The sample configuration with `pattern` replaced by `replacement` (sample_config.hpp).
  // `activate`: false leaves the backend inactive (its reads are kLost). `injection`: the
  // loop reads the plant through a fault-injecting backend.
  explicit LoopFixture(const std::string& pattern = {}, const std::string& replacement = {},
                       std::int64_t max_stall_ns = 0, bool activate = true,
                       std::optional<Injection> injection = std::nullopt)
      : config_(service::parse_service_config(
            daemon::testing::sample_config_text(pattern, replacement), "test", ".")),
        plant_(actuator().plant),
        injector_(injection
                      ? std::optional<plant::FaultInjectingBackend>(
                            std::in_place, plant_, injection->random, std::move(injection->script))
                      : std::nullopt),
        loop_(backend(), params(max_stall_ns)) {
    if (activate) backend().activate();
  }

  const service::ActuatorConfig& actuator() const { return config_.actuators.at(0); }
  plant::SimulatedPlant& plant() { return plant_; }
  plant::FaultInjectingBackend& injector() { return *injector_; }
  ClosedLoop& loop() { return loop_; }
  std::int64_t now_ns() const { return static_cast<std::int64_t>(cycle_) * kPeriod_ns; }
  std::uint64_t cycle() const { return cycle_; }

  // One cycle (`latency_ns`: its wake-up latency, for the stall check).
  const LoopSample& step(std::int64_t latency_ns = 0) {
    rt::CycleInfo info;
    info.cycle = ++cycle_;
    info.scheduled_ns = now_ns();
    info.latency_ns = latency_ns;
    const LoopSample& sample = loop_.step(info);
    if (sample.active_faults != 0 && first_fault_cycle_ == 0) first_fault_cycle_ = cycle_;
    return sample;
  }
  // `seconds` of cycles; the last sample.
  LoopSample run(double seconds) {
    return run_cycles(static_cast<int>(std::lround(seconds / 100e-6)));
  }
  LoopSample run_cycles(int cycles) {
    LoopSample sample = loop_.sample();
    for (int i = 0; i < cycles; ++i) sample = step();
    return sample;
  }
  // Queues the next state (as the non-RT side does after a transition).
  void mode(service::State state, double stop_deceleration_m_s2 = 2.0) {
    send(ModeCommand{state, ++epoch_, stop_deceleration_m_s2});
  }
  // DISABLED, HOLD, ACTIVE, with `settle_s` in each.
  void activate(double settle_s = 0.02) {
    for (service::State s :
         {service::State::kDisabled, service::State::kHold, service::State::kActive}) {
      mode(s);
      run(settle_s);
    }
  }
  void send(const LoopCommand& command) { push_ok_ = loop_.inbox().try_push(command) && push_ok_; }
  bool all_pushed() const { return push_ok_; }
  std::uint64_t first_fault_cycle() const { return first_fault_cycle_; }

 private:
  plant::ActuatorBackend& backend() {
    if (injector_) return *injector_;
    return plant_;
  }
  loop::ClosedLoopParams params(std::int64_t max_stall_ns) const {
    loop::ClosedLoopParams p = service::closed_loop_params(actuator(), config_.rt);
    p.max_stall_ns = max_stall_ns;
    return p;
  }

  service::ServiceConfig config_;
  plant::SimulatedPlant plant_;
  std::optional<plant::FaultInjectingBackend> injector_;
  ClosedLoop loop_;
  std::uint64_t cycle_ = 0;
  std::uint64_t epoch_ = 0;
  std::uint64_t first_fault_cycle_ = 0;
  bool push_ok_ = true;
};

}  // namespace isa::loop::testing
