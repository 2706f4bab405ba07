// The tuning in force: what a TuningCommand carries to the RT side, already validated and
// designed (the linear design included, so the RT side never designs), and what Status
// publishes.
#pragma once

#include "isa/control/controller_selector.hpp"
#include "isa/control/demand_shaper.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/smc_tuning.hpp"

namespace isa::loop {

struct ActiveTuning {
  control::ControllerKind controller = control::ControllerKind::kSlidingMode;
  control::DemandSource demand_source = control::DemandSource::kConstrainedTrajectory;
  control::SmcTuning smc;
  control::LinearTuning linear;
  control::LinearDesign linear_design;
};

}  // namespace isa::loop
