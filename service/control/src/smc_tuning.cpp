#include "isa/control/smc_tuning.hpp"

#include "isa/idl/ranges.hpp"

namespace isa::control {

void SmcTuning::describe(config::FieldVisitor& v) {
  // The ranges are the wire's (isa/idl/ranges.hpp), shared with the clients.
  namespace r = idl::ranges;
  v.number("lambda_rad_s", lambda_rad_s, {r::kSmcLambda_rad_s.min, r::kSmcLambda_rad_s.max});
  v.number("eta_m_s3", eta_m_s3, {r::kSmcEta_m_s3.min, r::kSmcEta_m_s3.max});
  v.number("gain_bound", gain_bound, {r::kSmcGainBound.min, r::kSmcGainBound.max});
  v.number("g_factor", g_factor, {r::kSmcGFactor.min, r::kSmcGFactor.max});
}

void SmcTuning::validate() const {
  config::validate_fields(*this, "smc tuning");
}

}  // namespace isa::control
