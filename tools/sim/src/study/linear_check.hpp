// The linear baseline's own design targets, checked before any comparison: the design
// (design_linear_controller) and its margins on the linearised model, without and with the
// valve (second order, its delay) and the zero-order hold. Not real-time.
#pragma once

#include <cmath>

#include "isa/control/linear_controller.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::sim::study {

struct LinearCheck {
  control::LinearDesign design;
  double pm_no_valve_deg = NAN, pm_valve_deg = NAN, gm_valve_dB = NAN, crossover_hz = NAN;
};

LinearCheck check_linear_design(const plant::PlantParams& p, const control::LinearTuning& tuning);

}  // namespace isa::sim::study
