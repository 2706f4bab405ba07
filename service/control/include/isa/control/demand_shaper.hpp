// Demand selection: the raw setpoint, the four-pole linear demand filter (Fig. 24) or the
// constrained trajectory generator (Fig. 26 with its series filter), one of them active.
//
// Bumpless switching: a newly selected shaper starts at the last output (position,
// velocity, acceleration and jerk), so the demand the controller sees is continuous in all
// four across the switch. Switching to the raw setpoint is continuous only if the setpoint
// equals the current demand at rest (e.g. while holding position): the raw demand has no
// derivatives to match. The inactive shapers are not stepped.
// select(), step() and reset() are RT-safe; the constructor and validate() are not.
#pragma once

#include "isa/config/field_visitor.hpp"
#include "isa/control/demand.hpp"
#include "isa/control/linear_demand_filter.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/trajectory_generator.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::control {

// Stable numbers: configuration files and the IDL.
enum class DemandSource : int {
  kRaw = 0,                    // the setpoint, derivatives zero
  kLinearFilter = 1,           // LinearDemandFilter
  kConstrainedTrajectory = 2,  // ConstrainedTrajectoryGenerator
};

class DemandShaper {
 public:
  struct Params {
    LinearDemandFilter::Params linear_filter;
    ConstrainedTrajectoryGenerator::Params trajectory;

    // Sections "linear_filter" and "trajectory".
    void describe(config::FieldVisitor& visitor);
    // Throws config::ConfigError naming each bad field, its value and the allowed range.
    void validate() const;
  };

  // `model` must outlive the shaper. Throws config::ConfigError on bad params. Starts at rest
  // at 0 with `initial` selected.
  DemandShaper(const NominalModel& model, const Params& params,
               DemandSource initial = DemandSource::kRaw);

  // RT-safe. Takes effect at the next step(), from the last output.
  void select(DemandSource source) { requested_ = source; }
  // RT-safe. One period: the raw demand (a non-finite one holds the last finite one) and the
  // frame's supply and return pressures (trajectory acceleration limits).
  const Demand& step(double raw_demand_m, const plant::SensorFrame& frame, double dt_s);
  // RT-safe. Everything at rest at `position_m` (e.g. entering HOLD).
  void reset(double position_m) { reset(Demand{position_m, 0.0, 0.0, 0.0}); }
  // RT-safe. Every shaper continues from `state` (position and derivatives up to jerk), e.g.
  // taking over from a demand produced elsewhere; the raw demand becomes its position.
  void reset(const Demand& state);

  DemandSource source() const { return active_; }
  const Demand& output() const { return output_; }
  const LinearDemandFilter& linear_filter() const { return linear_filter_; }
  const ConstrainedTrajectoryGenerator& trajectory() const { return trajectory_; }

 private:
  LinearDemandFilter linear_filter_;
  ConstrainedTrajectoryGenerator trajectory_;
  DemandSource active_;
  DemandSource requested_;
  double raw_m_ = 0.0;
  Demand output_;
};

}  // namespace isa::control
