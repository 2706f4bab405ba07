// One isactl command ("step" of a run), parsed and converted to SI: what to do, nothing done.
#pragma once

#include <optional>
#include <string>

#include "isa/idl/types.hpp"

namespace isactl {

enum class StepKind {
  kList,
  kStatus,
  kClaim,
  kRelease,
  kStateCommand,  // enable, hold, activate, disable, quick-stop, reset
  kMotion,        // move, step, sine, sweep, stop
  kTune,
  kWatch,
  kAllStop,  // stop-all (every actuator), estop (--actuator): isa/v2/all_stop, no claim
};

// Changes to the tuning in force; what is not given stays as it is.
struct TuningChange {
  std::optional<isa_v2_ControllerKind> controller;
  std::optional<isa_v2_DemandSource> demand_source;
  std::optional<double> lambda_rad_s;
  std::optional<double> eta_m_s3;
  std::optional<double> gain_bound;
  std::optional<double> g_factor;
  std::optional<double> damping_ratio;
  std::optional<double> phase_margin_rad;
  std::optional<bool> dual_gain_compensation;
  bool changes_smc() const { return lambda_rad_s || eta_m_s3 || gain_bound || g_factor; }
  bool changes_linear() const {
    return damping_ratio || phase_margin_rad || dual_gain_compensation.has_value();
  }
};

struct Step {
  std::string name;  // the command as typed ("move", "quick-stop", ...)
  StepKind kind = StepKind::kList;
  isa_v2_StateCommandKind state_command = isa_v2_STATE_COMMAND_ENABLE;
  isa_v2_MotionCommand motion{};
  TuningChange tuning;
  double watch_duration_s = 0.0;  // 0: until Ctrl-C
};

}  // namespace isactl
