#include "isa/control/smc_tuning.hpp"

#include <string>

namespace isa::control {

const char* to_string(GainInversionKind kind) {
  switch (kind) {
    case GainInversionKind::kPiecewise:
      return "piecewise";
    case GainInversionKind::kExact:
      return "exact";
  }
  return nullptr;
}

void SmcTuning::describe(config::FieldVisitor& v) {
  v.number("lambda_rad_s", lambda_rad_s, {1e-3, kMaxLambda_rad_s});
  v.number("eta_m_s3", eta_m_s3, {0.0, 1e6});
  v.number("gain_bound", gain_bound, {1.0, 10.0});
  v.number("g_factor", g_factor, {0.0, 10.0});
}

void SmcTuning::validate() const {
  SmcTuning copy = *this;
  config::RangeValidator validator("smc tuning");
  copy.describe(validator);
  if (to_string(inversion) == nullptr) {
    // Only a value cast from a number (the wire) can be outside the enum.
    validator.add_problem("inversion = " + std::to_string(static_cast<int>(inversion)) +
                          " is not one of: 0 (piecewise), 1 (exact)");
  }
  validator.throw_if_problems();
}

}  // namespace isa::control
