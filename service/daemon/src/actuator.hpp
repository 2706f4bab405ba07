// One hosted actuator on the RT side: its backend (the simulated plant) and its closed loop
// (isa/loop/closed_loop.hpp: the whole loop and its ordered command inbox), plus the
// hand-offs back to the non-RT side: motion results, the last sweep, the loop's feedback.
//
// RT-safety: step() and the hand-offs are RT-safe; the constructor is not (it throws
// config::ConfigError on bad parameters).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "isa/loop/closed_loop.hpp"
#include "isa/plant/simulated_plant.hpp"
#include "isa/rt/latest_value.hpp"
#include "isa/rt/periodic_loop.hpp"
#include "isa/rt/spsc_ring.hpp"
#include "isa/service/service_config.hpp"

namespace isa::daemon {

// RT -> non-RT through a bounded queue: a motion's phase change (its reason is a static
// string).
using MotionUpdate = motion::MotionEvent;

// RT -> non-RT: the points of the last completed sweep, written before its kCompleted event.
struct SweepResult {
  std::uint64_t tag = 0;
  std::uint32_t count = 0;
  std::array<motion::SweepPoint, motion::kMaxSweepPoints> points{};
};

// RT -> non-RT, at the telemetry rate.
struct RtFeedback {
  std::uint64_t epoch = 0;               // the mode epoch the RT side runs
  bool at_rest = false;                  // STOPPING: the demand has come to rest at its stop target
  service::FaultSet active_faults = 0;   // fault causes the RT monitor sees now
  service::FaultSet latched_faults = 0;  // every fault the RT side latched since the reset
  std::array<char, 96> fault_reason{};   // the first latched fault, for people
  // Setpoints the RT side refused (a motion running, the state left ACTIVE, the safe state),
  // since start.
  std::uint64_t rt_refused_setpoints = 0;
  supervision::LinkCheck::Counts link;  // the backend's frames, since start
  std::int64_t frame_age_max_ns = 0;
};

// RT -> non-RT through the telemetry ring.
struct TelemetrySample {
  std::uint32_t actuator_index = 0;
  std::uint64_t sequence_number = 0;
  loop::LoopSample loop;
};

class Actuator {
 public:
  Actuator(const service::ActuatorConfig& config, const service::RtOptions& rt);
  Actuator(const Actuator&) = delete;
  Actuator& operator=(const Actuator&) = delete;

  // Not RT: configure and activate the backend; the error text, or "" when it is ready.
  std::string start_backend();
  // Not concurrent with step() (after the loop stopped): the backend stopped, valve at null.
  void stop_backend() { plant_.deactivate(); }

  // RT-safe. One loop cycle; fills `telemetry` when it is not null.
  // `loop_faults`: faults of the loop itself (rt_overrun), reported with the actuator's own.
  void step(const rt::CycleInfo& info, service::FaultSet loop_faults, TelemetrySample* telemetry);

  const service::ActuatorConfig& config() const { return config_; }
  // The simulated backend, for fault injection in tests; not while the RT loop runs.
  plant::SimulatedPlant& simulated_plant() { return plant_; }
  // The controllers' nominal model (non-RT users: tuning validation and design).
  const control::NominalModel& model() const { return loop_.model(); }
  // The non-RT side's end of the loop's command inbox.
  loop::CommandInbox& inbox() { return loop_.inbox(); }

  rt::SpscRing<MotionUpdate, 64> motion_out;
  rt::LatestValue<SweepResult> sweep_out;
  rt::LatestValue<RtFeedback> feedback_out;

 private:
  void publish_motion_events();

  const service::ActuatorConfig& config_;
  plant::SimulatedPlant plant_;
  loop::ClosedLoop loop_;
  std::uint64_t telemetry_sequence_ = 0;
};

}  // namespace isa::daemon
