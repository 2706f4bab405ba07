#include "isa/control/smc_tuning.hpp"

#include <array>
#include <string>

#include "isa/idl/ranges.hpp"

namespace isa::control {

namespace {

// The configuration files' words for the inversion (isa-service.yaml, isa-sim scenarios).
constexpr std::array<config::Word<GainInversionKind>, 2> kInversionWords{
    {{"piecewise", GainInversionKind::kPiecewise}, {"exact", GainInversionKind::kExact}}};

}  // namespace

const char* to_string(GainInversionKind kind) {
  for (const auto& w : kInversionWords) {
    if (w.value == kind) return w.word.data();  // the words are literals: terminated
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
  v.word("inversion", kInversionWords, inversion);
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
