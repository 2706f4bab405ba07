#include "isa/plant/spool_land.hpp"

#include <cmath>

namespace isa::plant {

SpoolLand::SpoolLand(const LandParams& params)
    : params_(params),
      leakage_exponent_1_m_(1.0 / (params.leakage_breakpoint_m - params.overlap_m)),
      area_at_leakage_breakpoint_m2_(params.area_gradient_m2_m *
                                     (params.leakage_breakpoint_m - params.overlap_m)),
      saturation_area_sq_m4_(params.saturation_area_m2 * params.saturation_area_m2) {}

Orifice::Orifice(double flow_constant, double laminar_transition_pressure_Pa)
    : kv_(flow_constant),
      transition_Pa_(laminar_transition_pressure_Pa),
      sqrt_transition_(std::sqrt(laminar_transition_pressure_Pa)) {}

}  // namespace isa::plant
