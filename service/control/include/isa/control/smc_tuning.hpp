// Tuning of the sliding mode controller (paper Sec. 4.1) as a validated value type.
#pragma once

#include <numbers>

#include "isa/config/field_visitor.hpp"
#include "isa/idl/ranges.hpp"

namespace isa::control {

struct SmcTuning {
  // Error-dynamics bandwidth: s = e'' + 2 lambda e' + lambda^2 e.
  double lambda_rad_s = 2.0 * std::numbers::pi * 45.0;
  // Reaching rate [m/s^3]: s has the unit of acceleration, so V' <= -eta |s| makes eta a jerk.
  // The paper's "500" (no unit given) read as 500 m/s^3: at 0.5 m/s^3 (its mm reading) a raw
  // step barely leaves the boundary layer (see the eta sweep in the study).
  double eta_m_s3 = 500.0;
  // Multiplicative bound on the control-gain error, B >= 1 (Table 2: 1.2 x 1.1 x 1.1 x 1.02).
  double gain_bound = 1.48;
  // G(x) = g_factor * beta/m (A1^2/V1 + A2^2/V2) |x2| (Eq. 41).
  double g_factor = 0.32;

  // The upper end of lambda's range (isa/idl/ranges.hpp, shared with the clients).
  static constexpr double kMaxLambda_rad_s = idl::ranges::kSmcLambda_rad_s.max;

  // Describes the fields with their ranges (YAML loading and validation share it).
  void describe(config::FieldVisitor& visitor);
  // Throws config::ConfigError naming each bad field, its value and the allowed range.
  void validate() const;
};

}  // namespace isa::control
