// The closed loop of one actuator, wired in one place (issue 12 item 1). One step() per loop
// cycle:
//
//   backend.read(now) -> link check -> state estimator -> commands (inbox, in order)
//     -> demand pipeline (setpoints, motions, hold, stop) -> controller selector (SMC / linear)
//     -> fault monitor -> safe state on the first fault -> backend.write(spool command, now)
//
// The daemon's RT thread, isa-sim's study, the control tests and isa-bench all run this
// class, so what the study measures is what the service runs. It knows no DDS, no threads
// and no clocks: the caller passes the cycle (rt::CycleInfo) and the loop's own faults (late
// wake-ups in a row).
//
// Who decides what: the state machine lives on the non-RT side, which validates every
// command; this loop follows the states it is sent (ModeCommand) and reports back what the
// non-RT side needs (epoch, at_rest, faults, refused setpoints, motion events). The first
// fault latches the safe state here, before the non-RT side has seen it: one known before
// the controller runs (the link's, the loop's own) already sets that cycle's command, one
// the monitor finds sets the next cycle's. It stays until a ModeCommand takes FAULT to
// DISABLED (a successful RESET).
//
// Two clocks (issue 10 item 2): the loop's (the periods a step stands for: the demand and
// the controllers run that long) and the backend's (the time between frames: what the
// estimator and the sensor checks judge).
//
// RT-safety: step() and the inbox are RT-safe (no allocation, locks, logging or exceptions);
// the constructor is not (it throws config::ConfigError on bad parameters).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "isa/control/controller_selector.hpp"
#include "isa/control/demand.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/sliding_mode_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/loop/loop_command.hpp"
#include "isa/motion/demand_pipeline.hpp"
#include "isa/plant/actuator_backend.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/rt/periodic_loop.hpp"
#include "isa/service/fault.hpp"
#include "isa/supervision/fault_monitor.hpp"
#include "isa/supervision/link_check.hpp"
#include "isa/supervision/reason_text.hpp"
#include "isa/supervision/safe_action.hpp"
#include "isa/supervision/supervision_limits.hpp"

namespace isa::loop {

struct ClosedLoopParams {
  double period_s = 100e-6;
  // The controllers' and estimator's own model of the actuator.
  plant::PlantParams nominal = plant::default_plant_params();
  // The device's parameters the monitor checks against (stroke, spool range, sensor ranges).
  plant::PlantParams device = plant::default_plant_params();
  control::StateEstimator::Params estimator;  // its period_s is set to period_s
  motion::DemandPipeline::Params pipeline;
  control::ControllerSelector::Params selector;
  ActiveTuning tuning;  // in force from the start
  supervision::SupervisionLimits supervision;
  supervision::SafeState safe_state = supervision::SafeState::kHold;
  supervision::LinkCheck::Params link;  // frames missed in a row: backend_link fault
  // A loop stall (info.latency_ns) longer than this is an rt_overrun fault: a device does not
  // wait for the loop. 0: stalls are not faults (the simulated plant waits).
  std::int64_t max_stall_ns = 0;
  // false: faults are detected and reported but the loop carries on as if none had come (the
  // study measures a controller, unstable ones included, not the service's protection).
  bool act_on_faults = true;
};

// One cycle of the loop, as telemetry publishes it.
struct LoopSample {
  std::int64_t time_ns = 0;  // the cycle's time (loop clock)
  plant::ReadStatus read_status = plant::ReadStatus::kFresh;
  plant::SensorFrame frame;  // what the loop used
  control::StateEstimate estimate;
  double mass_ratio = 1.0;
  control::Demand demand;
  control::SmcOutput smc;        // valid when controller is kSlidingMode
  control::LinearOutput linear;  // valid when controller is kLinear
  control::ControllerKind controller = control::ControllerKind::kSlidingMode;
  double transfer_offset_m = 0.0;
  double spool_command_m = 0.0;
  service::State state = service::State::kInit;
  service::LimitFlags limit_flags = 0;
  service::FaultSet active_faults = 0;  // fault causes present this cycle
};

class ClosedLoop {
 public:
  // `backend` must outlive the loop and be active before the first step().
  ClosedLoop(plant::ActuatorBackend& backend, const ClosedLoopParams& params);
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  // The commands for this loop; step() takes all that are queued, in order.
  CommandInbox& inbox() { return inbox_; }

  // RT-safe. One cycle (info.periods periods of the loop clock).
  const LoopSample& step(const rt::CycleInfo& info, service::FaultSet loop_faults = 0);

  // ---- what the non-RT side reads back (after step) ----
  const LoopSample& sample() const { return sample_; }
  std::uint64_t epoch() const { return mode_.epoch; }  // of the last ModeCommand taken
  // STOPPING: the demand has come to rest at its stop target (and no fault latched).
  bool at_rest() const;
  service::FaultSet latched_faults() const { return latched_faults_; }
  bool fault_latched() const { return fault_latched_; }
  // The first latched fault, for people ("" if none).
  std::string_view fault_reason() const { return fault_reason_.data(); }
  // Setpoints refused here (a fault latched, a motion running, the state left ACTIVE after
  // the non-RT side took them), since construction.
  std::uint64_t refused_setpoints() const { return refused_setpoints_; }
  // Motion phase changes of the last step(), oldest first: the pipeline's, and an ABORTED for
  // a motion that could not start.
  std::span<const motion::MotionEvent> motion_events() const {
    return {events_.data(), event_count_};
  }
  std::uint64_t dropped_motion_events() const { return dropped_events_; }

  const motion::DemandPipeline& pipeline() const { return pipeline_; }
  const control::StateEstimator& estimator() const { return estimator_; }
  const control::NominalModel& model() const { return model_; }
  const control::ControllerSelector& selector() const { return selector_; }
  const control::SlidingModeController& smc() const { return smc_; }
  const supervision::LinkCheck& link() const { return link_; }

 private:
  void take_commands();
  void apply(const ModeCommand& mode);
  void apply(const SetpointCommand& setpoint);
  void apply(const MotionCommand& motion);
  void apply(const TuningCommand& tuning);
  void add_event(const motion::MotionEvent& event);
  // One closed-loop cycle following the demand pipeline: the spool command.
  double close_loop(std::int64_t now_ns, double dt, service::LimitFlags& limit_flags);
  double safe_command(std::int64_t now_ns, double dt, service::LimitFlags& limit_flags);
  void latch_fault(service::FaultSet faults, service::FaultSet link_faults);
  service::FaultSet stall_faults(const rt::CycleInfo& info);
  double frame_dt(const plant::SensorFrame& frame);

  plant::ActuatorBackend& backend_;
  ClosedLoopParams params_;
  control::NominalModel model_;
  control::StateEstimator estimator_;
  control::SlidingModeController smc_;
  control::LinearController linear_;
  control::ControllerSelector selector_;
  motion::DemandPipeline pipeline_;
  supervision::FaultMonitor monitor_;
  supervision::LinkCheck link_;
  double retract_spool_m_;
  CommandInbox inbox_;

  ModeCommand mode_{};
  plant::BackendFrame frame_;
  LoopSample sample_;
  bool fault_latched_ = false;
  bool hold_in_fault_ = false;  // the loop was closed when the fault came
  service::FaultSet latched_faults_ = 0;
  std::array<char, 96> fault_reason_{};
  supervision::ReasonText loop_fault_reason_;  // a loop fault's reason (the monitor has none)
  std::uint64_t refused_setpoints_ = 0;
  double last_frame_time_s_ = -1.0;  // < 0: no frame yet

  static constexpr std::size_t kEventCapacity = 16;
  std::array<motion::MotionEvent, kEventCapacity> events_{};
  std::size_t event_count_ = 0;
  std::uint64_t dropped_events_ = 0;
};

}  // namespace isa::loop
