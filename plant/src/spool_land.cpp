#include "isa/plant/spool_land.hpp"

#include <cmath>

namespace isa::plant {

SpoolLand::SpoolLand(const LandParams& params)
    : params_(params),
      leakage_exponent_1_m_(1.0 / (params.leakage_breakpoint_m - params.overlap_m)),
      area_at_leakage_breakpoint_m2_(params.area_gradient_m2_m *
                                     (params.leakage_breakpoint_m - params.overlap_m)),
      saturation_area_sq_m4_(params.saturation_area_m2 * params.saturation_area_m2) {}

double SpoolLand::area_gradient_m2_m(double x) const {
  const LandParams& p = params_;
  const double a = edge_area_m2(x);
  double edge_gradient = p.area_gradient_m2_m;
  if (x <= p.leakage_breakpoint_m) {
    edge_gradient = leakage_exponent_1_m_ * a;
  } else if (x > p.dual_gain_breakpoint_m) {
    edge_gradient = p.gain_ratio * p.area_gradient_m2_m;
  }
  // d/da [a s / sqrt(a^2 + s^2)] = s^3 / (a^2 + s^2)^(3/2)
  const double r = a * a + saturation_area_sq_m4_;
  return edge_gradient * params_.saturation_area_m2 * saturation_area_sq_m4_ / (r * std::sqrt(r));
}

Orifice::Orifice(double flow_constant, double laminar_transition_pressure_Pa)
    : kv_(flow_constant),
      transition_Pa_(laminar_transition_pressure_Pa),
      sqrt_transition_(std::sqrt(laminar_transition_pressure_Pa)) {}

}  // namespace isa::plant
