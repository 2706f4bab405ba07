// One hosted actuator on the RT side: its backend (the simulated plant), the controllers' own
// nominal model, the state estimator, the demand pipeline (setpoints, motions, stops), the
// controllers (SMC and linear, one selected), the fault monitor and safe state, and
// the mailboxes through which the non-RT side drives it.
//
// Who decides what: the state machine lives on the non-RT (DDS) side, which validates every
// command and publishes the result; the RT side follows the state it is handed (ModeCommand,
// with an epoch that changes on every transition so a re-entered HOLD latches afresh) and
// reports back (RtFeedback) what the non-RT side needs to finish a STOPPING.
//
// RT-safety: step() and the mailboxes are RT-safe (no allocation, no locks, no syscalls);
// the constructor is not (it throws config::ConfigError on bad parameters).
#pragma once

#include <array>
#include <cstdint>

#include "isa/control/controller_selector.hpp"
#include "isa/control/demand.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/sliding_mode_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/motion/demand_pipeline.hpp"
#include "isa/plant/sensor_frame.hpp"
#include "isa/plant/simulated_plant.hpp"
#include "isa/rt/latest_value.hpp"
#include "isa/rt/periodic_loop.hpp"
#include "isa/rt/spsc_ring.hpp"
#include "isa/service/fault.hpp"
#include "isa/service/service_config.hpp"
#include "isa/service/state_machine.hpp"
#include "isa/supervision/fault_monitor.hpp"
#include "isa/supervision/reason_text.hpp"
#include "isa/supervision/safe_action.hpp"
#include "tuning.hpp"

namespace isa::daemon {

// Non-RT -> RT: the state to run in.
struct ModeCommand {
  service::State state = service::State::kInit;
  std::uint64_t epoch = 0;              // +1 per transition
  double stop_deceleration_m_s2 = 2.0;  // STOPPING: how hard to brake
};

// Non-RT -> RT through a bounded queue (every one of a burst is carried, in order; the DDS side
// counts what does not fit): a validated setpoint, valid only in the ACTIVE epoch it was sent
// in.
struct SetpointCommand {
  motion::TimedSetpoint setpoint;
  std::int64_t arrival_ns = 0;  // when the DDS side took it (service time base)
  std::uint64_t epoch = 0;
};

// Non-RT -> RT through a bounded queue: a validated motion command.
struct MotionRequest {
  motion::MotionSpec spec;
  std::uint64_t tag = 0;  // the DDS side's handle for its results
  std::uint64_t epoch = 0;
};

// RT -> non-RT through a bounded queue: a motion's phase change (MotionEvent's reason is a
// static string).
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
  // Setpoints the RT side refused (a motion running, the epoch gone, the safe state), since
  // start.
  std::uint64_t rt_refused_setpoints = 0;
};

// RT -> non-RT through the telemetry ring: a plain struct (not the DDS type).
struct TelemetrySample {
  std::uint32_t actuator_index = 0;
  std::uint64_t sequence_number = 0;
  std::int64_t sample_time_ns = 0;
  plant::SensorFrame frame;
  control::StateEstimate estimate;
  double mass_ratio = 1.0;
  control::Demand demand;
  control::SmcOutput smc;  // valid when controller is kSlidingMode
  control::ControllerKind controller = control::ControllerKind::kSlidingMode;
  double transfer_offset_m = 0.0;
  double spool_command_m = 0.0;
  service::State state = service::State::kInit;
  std::uint32_t limit_flags = 0;
  service::FaultSet active_faults = 0;
};

class Actuator {
 public:
  Actuator(const service::ActuatorConfig& config, const service::RtOptions& rt);
  Actuator(const Actuator&) = delete;
  Actuator& operator=(const Actuator&) = delete;

  // RT-safe. One loop call: frame -> estimate -> demand -> valve -> plant (info.periods
  // periods). Fills `telemetry` when it is not null.
  // `loop_faults`: faults of the loop itself (rt_overrun), reported with the actuator's own.
  void step(const rt::CycleInfo& info, service::FaultSet loop_faults, TelemetrySample* telemetry);
  // Not concurrent with step() (after the loop stopped): valve to null.
  void apply_valve_null() { plant_.apply_valve_command(0.0); }

  const service::ActuatorConfig& config() const { return config_; }
  // The simulated backend, for fault injection in tests; not while the RT loop runs.
  plant::SimulatedPlant& simulated_plant() { return plant_; }
  // The controllers' nominal model (non-RT users: tuning validation and design).
  const control::NominalModel& model() const { return model_; }

  rt::LatestValue<ModeCommand> mode_in;
  // As many as the setpoint interpolator holds: a burst drained by the DDS side in one pass
  // reaches the interpolator whole.
  static constexpr std::size_t kSetpointQueue = 16;
  rt::SpscRing<SetpointCommand, kSetpointQueue> setpoint_in;
  rt::LatestValue<ActiveTuning> tuning_in;  // validated: applied at the next cycle
  rt::SpscRing<MotionRequest, 16> motion_in;
  rt::SpscRing<MotionUpdate, 64> motion_out;
  rt::LatestValue<SweepResult> sweep_out;
  rt::LatestValue<RtFeedback> feedback_out;

 private:
  void enter(const ModeCommand& mode, const control::StateEstimate& estimate);
  void apply(const ActiveTuning& tuning);
  // One closed-loop period following the demand pipeline: the spool command.
  double close_loop(std::int64_t now_ns, const plant::SensorFrame& frame,
                    const control::StateEstimate& estimate, double dt, std::uint32_t& limit_flags);
  // A request of a later epoch than the one running: the mode for it first (the DDS side
  // writes the mode before it queues a request, but this side may read the mode mailbox
  // just before the write and the queue just after).
  void catch_up_mode(std::uint64_t epoch, const control::StateEstimate& estimate);
  void take_setpoints(const control::StateEstimate& estimate);
  void take_motion_requests(const control::StateEstimate& estimate);
  // The loop's own faults for this actuator's backend: a stall beyond rt.max_stall_s is an
  // rt_overrun on a hardware backend (the device does not wait); the simulated plant waits.
  service::FaultSet stall_faults(const rt::CycleInfo& info);
  // The backend's time since the previous frame (the sensor checks' and estimator's dt).
  double frame_dt(const plant::SensorFrame& frame);
  void publish_motion_events();
  // The first fault latches the safe state here, before the DDS side has seen it.
  void latch_fault(service::FaultSet faults, const control::StateEstimate& estimate);
  double safe_command(std::int64_t now_ns, const plant::SensorFrame& frame,
                      const control::StateEstimate& estimate, double dt,
                      std::uint32_t& limit_flags);

  const service::ActuatorConfig& config_;
  double period_s_;
  plant::SimulatedPlant plant_;
  control::NominalModel model_;
  control::StateEstimator estimator_;
  control::SlidingModeController smc_;
  control::LinearController linear_;
  control::ControllerSelector selector_;
  motion::DemandPipeline pipeline_;
  supervision::FaultMonitor monitor_;
  double retract_spool_m_;
  ModeCommand mode_{};
  double spool_command_m_ = 0.0;
  // Set by the first fault, cleared by the FAULT -> DISABLED of a successful RESET.
  bool fault_latched_ = false;
  bool hold_in_fault_ = false;  // the loop was closed when the fault came
  service::FaultSet latched_faults_ = 0;
  std::array<char, 96> fault_reason_{};
  std::uint64_t telemetry_sequence_ = 0;
  std::uint64_t rt_refused_setpoints_ = 0;
  std::int64_t max_stall_ns_;
  supervision::ReasonText loop_fault_reason_;  // a loop fault's reason (the monitor has none)
  double last_frame_time_s_ = -1.0;            // < 0: no frame yet
};

}  // namespace isa::daemon
