// Selection between the sliding mode and the linear controller, with bumpless transfer.
//
// Both laws are static functions of the state and demand (the SMC's boundary layer aside), so
// at a switch their spool demands generally differ (an external load held by the SMC's
// model-based inversion, the linear law's overlap, noise). At the first step of the new
// controller the selector records the difference as a transfer offset,
//   offset = u_previous - u_new,   u = clamp(u_new + offset, spool range),
// so the spool demand does not jump, and decays the offset to zero with the time constant
// transfer_time_constant_s. The newly selected SMC has its boundary layer re-initialised at
// the demand. Only the active controller is stepped. design.md allows switching only in
// DISABLED or HOLD; the selector itself does not enforce that (the state machine does).
// select() and step() are RT-safe; the constructor and validate() are not.
#pragma once

#include "isa/config/field_visitor.hpp"
#include "isa/control/demand.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/sliding_mode_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::control {

// Stable numbers: configuration files and the IDL.
enum class ControllerKind : int {
  kSlidingMode = 0,
  kLinear = 1,
};

class ControllerSelector {
 public:
  struct Params {
    double transfer_time_constant_s = 0.02;

    void describe(config::FieldVisitor& visitor);
    // Throws config::ConfigError naming the field, its value and the allowed range.
    void validate() const;
  };

  struct Output {
    double spool_demand_m = 0.0;
    double transfer_offset_m = 0.0;  // what is added to the active controller's demand
    ControllerKind kind = ControllerKind::kSlidingMode;
  };

  // The model and controllers must outlive the selector. Throws config::ConfigError.
  ControllerSelector(const NominalModel& model, SlidingModeController& smc,
                     LinearController& linear, ControllerKind initial, const Params& params);

  // RT-safe. Takes effect at the next step().
  void select(ControllerKind kind) { requested_ = kind; }
  // RT-safe. The loop closes afresh (e.g. DISABLED -> HOLD): the next step() starts the
  // requested controller without a transfer from the last closed-loop output.
  void reset() {
    started_ = false;
    output_.transfer_offset_m = 0.0;
  }
  // RT-safe.
  const Output& step(const plant::SensorFrame& frame, const StateEstimate& estimate,
                     const Demand& demand, double dt_s);

  ControllerKind kind() const { return output_.kind; }
  const Output& output() const { return output_; }
  // The active controller's last output (the other one's is stale).
  const SmcOutput& smc_output() const { return smc_output_; }
  const LinearOutput& linear_output() const { return linear_output_; }

 private:
  const NominalModel* model_;
  SlidingModeController* smc_;
  LinearController* linear_;
  Params params_;
  ControllerKind requested_;
  bool started_ = false;
  Output output_;
  SmcOutput smc_output_;
  LinearOutput linear_output_;
};

}  // namespace isa::control
