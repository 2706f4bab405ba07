#include "isa/control/smc_tuning.hpp"

namespace isa::control {

void SmcTuning::describe(config::FieldVisitor& v) {
  v.number("lambda_rad_s", lambda_rad_s, {1e-3, kMaxLambda_rad_s});
  v.number("eta_m_s3", eta_m_s3, {0.0, 1e6});
  v.number("gain_bound", gain_bound, {1.0, 10.0});
  v.number("g_factor", g_factor, {0.0, 10.0});
}

void SmcTuning::validate() const {
  config::validate_fields(*this, "smc tuning");
}

}  // namespace isa::control
