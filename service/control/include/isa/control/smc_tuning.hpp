// Tuning of the sliding mode controller (paper Sec. 4.1) as a validated value type.
#pragma once

#include <numbers>

#include "isa/config/field_visitor.hpp"
#include "isa/idl/ranges.hpp"

namespace isa::control {

// How the demanded b-hat is turned into a spool position (gain_inversion.hpp). Stable numbers:
// configuration files and the IDL.
enum class GainInversionKind : int {
  kPiecewise = 0,  // "piecewise": the paper's six-region linear model (Eq. 36)
  kExact = 1,      // "exact": Eq. (35) itself, solved by a bracketed Newton iteration
};

// "piecewise" | "exact" (nullptr for a value outside the enum).
const char* to_string(GainInversionKind kind);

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
  // The paper's piecewise inversion by default. A change is bumpless: the controller blends
  // the two inverses with the same slew as the numbers (sliding_mode_controller.hpp).
  GainInversionKind inversion = GainInversionKind::kPiecewise;

  // Above this the valve (200 Hz, its 0.2 ms delay) makes the loop unstable long before; the
  // range still lets a user find the limit (paper: 50-55 Hz). Shared with the clients
  // (isa/idl/ranges.hpp).
  static constexpr double kMaxLambda_rad_s = idl::ranges::kSmcLambda_rad_s.max;

  // Describes every field (the numbers with their ranges, `inversion` as "piecewise" or
  // "exact"); YAML loading and validation share it.
  void describe(config::FieldVisitor& visitor);
  // Throws config::ConfigError naming each bad field, its value and the allowed range (or
  // values, for `inversion`).
  void validate() const;
};

}  // namespace isa::control
