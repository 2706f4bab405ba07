#include "isa/control/controller_selector.hpp"

#include <algorithm>
#include <cmath>

namespace isa::control {

void ControllerSelector::Params::describe(config::FieldVisitor& v) {
  v.number("transfer_time_constant_s", transfer_time_constant_s, {1e-4, 10.0});
}

void ControllerSelector::Params::validate() const {
  config::validate_fields(*this, "controller selector");
}

namespace {
const ControllerSelector::Params& validated(const ControllerSelector::Params& params) {
  params.validate();
  return params;
}
}  // namespace

ControllerSelector::ControllerSelector(const NominalModel& model, SlidingModeController& smc,
                                       LinearController& linear, ControllerKind initial,
                                       const Params& params)
    : model_(&model),
      smc_(&smc),
      linear_(&linear),
      params_(validated(params)),
      requested_(initial) {
  output_.kind = initial;
}

const ControllerSelector::Output& ControllerSelector::step(const plant::SensorFrame& frame,
                                                           const StateEstimate& estimate,
                                                           const Demand& demand, double dt_s) {
  const bool switching = started_ && requested_ != output_.kind;
  if (switching && requested_ == ControllerKind::kSlidingMode) smc_->reset(demand);
  output_.kind = requested_;

  double u = 0.0;
  if (output_.kind == ControllerKind::kSlidingMode) {
    smc_output_ = smc_->step(frame, estimate, demand, dt_s);
    u = smc_output_.spool_demand_m;
  } else {
    linear_output_ = linear_->step(frame, estimate, demand, dt_s);
    u = linear_output_.spool_demand_m;
  }

  if (switching) {
    output_.transfer_offset_m = output_.spool_demand_m - u;
  } else if (dt_s > 0.0 && std::isfinite(dt_s)) {
    output_.transfer_offset_m *= std::exp(-dt_s / params_.transfer_time_constant_s);
  }
  const double range = model_->spool_range_m();
  output_.spool_demand_m = std::clamp(u + output_.transfer_offset_m, -range, range);
  started_ = true;
  return output_;
}

}  // namespace isa::control
