#include "isa/control/demand_shaper.hpp"

#include <cmath>

namespace isa::control {

void DemandShaper::Params::describe(config::FieldVisitor& v) {
  v.begin_section("linear_filter");
  linear_filter.describe(v);
  v.end_section();
  v.begin_section("trajectory");
  trajectory.describe(v);
  v.end_section();
}

void DemandShaper::Params::validate() const {
  linear_filter.validate();
  trajectory.validate();
}

DemandShaper::DemandShaper(const NominalModel& model, const Params& params, DemandSource initial)
    : linear_filter_(params.linear_filter),
      trajectory_(model, params.trajectory),
      active_(initial),
      requested_(initial) {
  reset(0.0);
}

void DemandShaper::reset(const Demand& state) {
  raw_m_ = state.position_m;
  output_ = state;
  linear_filter_.reset(output_);
  trajectory_.reset(output_);
}

const Demand& DemandShaper::step(double raw_demand_m, const plant::SensorFrame& frame,
                                 double dt_s) {
  if (std::isfinite(raw_demand_m)) raw_m_ = raw_demand_m;
  if (requested_ != active_) {
    // Bumpless: the new shaper continues from the demand the controller last saw.
    if (requested_ == DemandSource::kLinearFilter) linear_filter_.reset(output_);
    if (requested_ == DemandSource::kConstrainedTrajectory) trajectory_.reset(output_);
    active_ = requested_;
  }
  switch (active_) {
    case DemandSource::kLinearFilter:
      output_ = linear_filter_.step(raw_m_, dt_s);
      break;
    case DemandSource::kConstrainedTrajectory:
      output_ =
          trajectory_.step(raw_m_, frame.supply_pressure_Pa, frame.return_pressure_Pa, dt_s).demand;
      break;
    case DemandSource::kRaw:
    default:
      output_ = Demand{raw_m_, 0.0, 0.0, 0.0};
      break;
  }
  return output_;
}

}  // namespace isa::control
