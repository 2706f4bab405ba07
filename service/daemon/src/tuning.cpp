#include "tuning.hpp"

#include "isa/config/field_visitor.hpp"

namespace isa::daemon {

// Controller kind, demand source and gain inversion cross the wire by static_cast (here, in
// the Status and in the Telemetry): the IDL's numbers must be the C++ ones.
static_assert(static_cast<int>(control::ControllerKind::kSlidingMode) ==
              isa_v2_CONTROLLER_SLIDING_MODE);
static_assert(static_cast<int>(control::ControllerKind::kLinear) == isa_v2_CONTROLLER_LINEAR);
static_assert(static_cast<int>(control::DemandSource::kRaw) == isa_v2_DEMAND_RAW);
static_assert(static_cast<int>(control::DemandSource::kLinearFilter) ==
              isa_v2_DEMAND_LINEAR_FILTER);
static_assert(static_cast<int>(control::DemandSource::kConstrainedTrajectory) ==
              isa_v2_DEMAND_CONSTRAINED_TRAJECTORY);
static_assert(static_cast<int>(control::GainInversionKind::kPiecewise) ==
              isa_v2_INVERSION_PIECEWISE);
static_assert(static_cast<int>(control::GainInversionKind::kExact) == isa_v2_INVERSION_EXACT);

namespace {

std::string joined(const config::ConfigError& error) {
  std::string text;
  for (const std::string& problem : error.problems()) text += (text.empty() ? "" : "; ") + problem;
  return text;
}

Verdict invalid(std::string reason) {
  return {isa_v2_RESULT_REJECTED_INVALID, std::move(reason)};
}

std::string hz(double rad_s) {
  return config::format_number(rad_s / (2.0 * 3.14159265358979323846));
}

}  // namespace

std::string tuning_warning(const ActiveTuning& tuning, double lambda_max_rad_s) {
  if (tuning.smc.lambda_rad_s <= lambda_max_rad_s) return {};
  return "smc.lambda_rad_s = " + config::format_number(tuning.smc.lambda_rad_s) + " (2 pi " +
         hz(tuning.smc.lambda_rad_s) +
         " Hz) is beyond lambda_max_rad_s = " + config::format_number(lambda_max_rad_s) +
         " (2 pi " + hz(lambda_max_rad_s) + " Hz)";
}

TuningDecision decide_tuning(const isa_v2_TuningRequest& request, const ActiveTuning& current,
                             service::State state, const control::NominalModel& model,
                             double lambda_max_rad_s) {
  TuningDecision decision{{}, current};
  ActiveTuning& next = decision.tuning;
  const auto kind = static_cast<unsigned>(request.controller_kind);
  if (kind > static_cast<unsigned>(control::ControllerKind::kLinear)) {
    decision.verdict = invalid("controller_kind = " + std::to_string(kind) + " is not in [0, 1]");
    return decision;
  }
  const auto source = static_cast<unsigned>(request.demand_source);
  if (source > static_cast<unsigned>(control::DemandSource::kConstrainedTrajectory)) {
    decision.verdict = invalid("demand_source = " + std::to_string(source) + " is not in [0, 2]");
    return decision;
  }
  next.controller = static_cast<control::ControllerKind>(kind);
  next.demand_source = static_cast<control::DemandSource>(source);
  if (next.controller != current.controller && !service::controller_switch_allowed(state)) {
    decision.verdict = {isa_v2_RESULT_REJECTED_STATE,
                        "controller_kind changes only in DISABLED or HOLD; the actuator is " +
                            std::string(service::to_string(state))};
    return decision;
  }
  try {
    if (request.has_smc) {
      // A request from isa::v1 (no inversion field) arrives with the inversion in force
      // (idl::to_v2), so it keeps it. An out-of-range value is caught by validate().
      next.smc = {request.smc.lambda_rad_s, request.smc.eta_m_s3, request.smc.gain_bound,
                  request.smc.g_factor,
                  static_cast<control::GainInversionKind>(request.smc.inversion)};
      config::validate_fields(next.smc, "smc");
      next.smc.validate();
      if (next.smc.lambda_rad_s > lambda_max_rad_s && !request.allow_beyond_lambda_max) {
        decision.verdict = invalid(tuning_warning(next, lambda_max_rad_s) +
                                   ": set allow_beyond_lambda_max to stage it anyway");
        return decision;
      }
    }
    if (request.has_linear) {
      // isa::v1 carries no Kv choice: the one in force stays.
      next.linear = {request.linear.damping_ratio, request.linear.phase_margin_rad,
                     request.linear.dual_gain_compensation,
                     current.linear.incremental_velocity_gain};
      next.linear_design = control::design_linear_controller(model, next.linear);
    }
  } catch (const config::ConfigError& error) {
    decision.verdict = invalid(joined(error));
    return decision;
  }
  const std::string warning = tuning_warning(next, lambda_max_rad_s);
  decision.verdict.reason =
      warning.empty() ? "tuning staged" : "tuning staged; warning: " + warning;
  return decision;
}

void to_idl(const control::SmcTuning& in, isa_v2_SmcTuning& out) {
  out.lambda_rad_s = in.lambda_rad_s;
  out.eta_m_s3 = in.eta_m_s3;
  out.gain_bound = in.gain_bound;
  out.g_factor = in.g_factor;
  out.inversion = static_cast<isa_v2_GainInversion>(in.inversion);
}

void to_idl(const control::LinearTuning& in, isa_v2_LinearTuning& out) {
  out.damping_ratio = in.damping_ratio;
  out.phase_margin_rad = in.phase_margin_rad;
  out.dual_gain_compensation = in.dual_gain_compensation;
}

}  // namespace isa::daemon
