#include "isa/control/smc_tuning.hpp"

#include <string>

#include "isa/idl/ranges.hpp"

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
  // The ranges are the wire's (isa/idl/ranges.hpp), shared with the clients.
  namespace r = idl::ranges;
  v.number("lambda_rad_s", lambda_rad_s, {r::kSmcLambda_rad_s.min, r::kSmcLambda_rad_s.max});
  v.number("eta_m_s3", eta_m_s3, {r::kSmcEta_m_s3.min, r::kSmcEta_m_s3.max});
  v.number("gain_bound", gain_bound, {r::kSmcGainBound.min, r::kSmcGainBound.max});
  v.number("g_factor", g_factor, {r::kSmcGFactor.min, r::kSmcGFactor.max});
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
