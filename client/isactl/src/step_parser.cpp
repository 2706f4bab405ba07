#include "step_parser.hpp"

#include <cmath>
#include <vector>

#include "arguments.hpp"
#include "isa/client/motion.hpp"
#include "isa/client/text.hpp"

namespace isactl {

namespace {
constexpr long long kMaxSweepPoints = isa_v2_MAX_SWEEP_POINTS;
constexpr long long kMaxCycles = 1000;  // the service's bound
}  // namespace

// The raw flag values in the user's units; converted by step_of().
struct StepCommands::Flags {
  struct Command {
    CLI::App* app;
    StepKind kind;
  };
  std::vector<Command> commands;

  double to_mm = NAN;
  double max_velocity_mm_s = 0.0, max_acceleration_mm_s2 = 0.0, max_jerk_mm_s3 = 0.0;
  double centre_mm = NAN, amplitude_mm = NAN, frequency_hz = NAN, duration_s = 0.0;
  double from_hz = NAN, to_hz = NAN;
  long long points = 0;
  long long settle_cycles = isa::client::kDefaultSettleCycles;
  long long measure_cycles = isa::client::kDefaultMeasureCycles;

  std::string controller, demand_source, dual_gain;
  double lambda_hz = NAN, eta_m_s3 = NAN, gain_bound = NAN, g_factor = NAN;
  double damping_ratio = NAN, phase_margin_deg = NAN;

  double watch_duration_s = 0.0;

  CLI::App* add(CLI::App& app, const std::string& name, const std::string& help, StepKind kind) {
    CLI::App* command = app.add_subcommand(name, help);
    commands.push_back({command, kind});
    return command;
  }
};

StepCommands::StepCommands(CLI::App& app) : flags_(std::make_unique<Flags>()) {
  Flags& f = *flags_;
  f.add(app, "list", "actuators on the domain, their state and owner", StepKind::kList);
  f.add(app, "status", "the actuator's Status: state, faults, owner, tuning, loop, provenance",
        StepKind::kStatus);
  f.add(app, "claim", "take command rights (held while this process runs)", StepKind::kClaim);
  f.add(app, "release", "give command rights back", StepKind::kRelease);
  for (const char* name : {"enable", "hold", "activate", "disable", "quick-stop", "reset"})
    f.add(app, name, std::string("state command ") + name, StepKind::kStateCommand);

  CLI::App* move = f.add(app, "move", "move through the trajectory generator", StepKind::kMotion);
  move->add_option("--to-mm", f.to_mm, "target position [mm from the retracted end stop]")
      ->required();
  move->add_option("--max-velocity-mm-s", f.max_velocity_mm_s, "velocity limit (0: configured)");
  move->add_option("--max-acceleration-mm-s2", f.max_acceleration_mm_s2,
                   "acceleration limit (0: configured)");
  move->add_option("--max-jerk-mm-s3", f.max_jerk_mm_s3, "jerk limit (0: configured)");

  CLI::App* step = f.add(app, "step", "raw step of the demand", StepKind::kMotion);
  step->add_option("--to-mm", f.to_mm, "target position [mm]")->required();

  CLI::App* sine = f.add(app, "sine", "sine about a centre", StepKind::kMotion);
  sine->add_option("--centre-mm", f.centre_mm, "mean position [mm]")->required();
  sine->add_option("--amplitude-mm", f.amplitude_mm, "amplitude [mm]")->required();
  sine->add_option("--frequency-hz", f.frequency_hz, "frequency [Hz]")->required();
  sine->add_option("--duration-s", f.duration_s, "how long [s] (0: until Ctrl-C)");

  CLI::App* sweep = f.add(app, "sweep", "stepped-sine frequency response", StepKind::kMotion);
  sweep->add_option("--centre-mm", f.centre_mm, "mean position [mm]")->required();
  sweep->add_option("--amplitude-mm", f.amplitude_mm, "amplitude [mm]")->required();
  sweep->add_option("--from-hz", f.from_hz, "first frequency [Hz]")->required();
  sweep->add_option("--to-hz", f.to_hz, "last frequency [Hz]")->required();
  sweep->add_option("--points", f.points, "log-spaced frequencies, 2..256")->required();
  sweep->add_option("--settle-cycles", f.settle_cycles, "periods discarded per frequency")
      ->capture_default_str();
  sweep->add_option("--measure-cycles", f.measure_cycles, "periods measured per frequency")
      ->capture_default_str();

  f.add(app, "stop", "end the running motion, come to rest (stays ACTIVE)", StepKind::kMotion);

  CLI::App* tune =
      f.add(app, "tune", "change the tuning (what is not given stays)", StepKind::kTune);
  tune->add_option("--controller", f.controller, "sliding_mode | linear (in DISABLED or HOLD)")
      ->check(CLI::IsMember({"sliding_mode", "linear"}));
  tune->add_option("--demand-source", f.demand_source,
                   "raw | linear_filter | constrained_trajectory")
      ->check(CLI::IsMember({"raw", "linear_filter", "constrained_trajectory"}));
  tune->add_option("--lambda-hz", f.lambda_hz, "SMC lambda as a frequency [Hz] (x 2 pi: rad/s)");
  tune->add_option("--eta-m-s3", f.eta_m_s3, "SMC reaching rate eta [m/s^3]");
  tune->add_option("--gain-bound", f.gain_bound, "SMC control-gain error bound B [-]");
  tune->add_option("--g-factor", f.g_factor, "SMC G(x) scale [-]");
  tune->add_option("--damping-ratio", f.damping_ratio, "linear: open-loop damping [-]");
  tune->add_option("--phase-margin-deg", f.phase_margin_deg, "linear: design phase margin [deg]");
  tune->add_option("--dual-gain-compensation", f.dual_gain, "linear: on | off")
      ->check(CLI::IsMember({"on", "off"}));

  CLI::App* watch =
      f.add(app, "watch", "live one-line view of telemetry (~10 Hz)", StepKind::kWatch);
  watch->add_option("--duration-s", f.watch_duration_s, "how long [s] (0: until Ctrl-C)");
}

StepCommands::~StepCommands() = default;

std::optional<Step> StepCommands::step_of() const {
  const Flags& f = *flags_;
  for (const Flags::Command& command : f.commands) {
    if (!command.app->parsed()) continue;
    Step step;
    step.name = command.app->get_name();
    step.kind = command.kind;
    switch (command.kind) {
      case StepKind::kStateCommand:
        step.state_command = *isa::client::parse_state_command(step.name);
        break;
      case StepKind::kMotion:
        if (step.name == "move") {
          step.motion = isa::client::move_to(
              position_m_from_mm("--to-mm", f.to_mm),
              non_negative_m_from_mm("--max-velocity-mm-s", f.max_velocity_mm_s),
              non_negative_m_from_mm("--max-acceleration-mm-s2", f.max_acceleration_mm_s2),
              non_negative_m_from_mm("--max-jerk-mm-s3", f.max_jerk_mm_s3));
        } else if (step.name == "step") {
          step.motion = isa::client::step_to(position_m_from_mm("--to-mm", f.to_mm));
        } else if (step.name == "sine") {
          step.motion = isa::client::sine(position_m_from_mm("--centre-mm", f.centre_mm),
                                          positive_m_from_mm("--amplitude-mm", f.amplitude_mm),
                                          positive_hz("--frequency-hz", f.frequency_hz),
                                          non_negative_s("--duration-s", f.duration_s));
        } else if (step.name == "sweep") {
          step.motion = isa::client::sweep(
              position_m_from_mm("--centre-mm", f.centre_mm),
              positive_m_from_mm("--amplitude-mm", f.amplitude_mm),
              positive_hz("--from-hz", f.from_hz), positive_hz("--to-hz", f.to_hz),
              count_in("--points", f.points, 2, kMaxSweepPoints),
              count_in("--settle-cycles", f.settle_cycles, 0, kMaxCycles),
              count_in("--measure-cycles", f.measure_cycles, 1, kMaxCycles));
          if (!(f.to_hz > f.from_hz))
            throw UsageError("--to-hz = " + std::to_string(f.to_hz) +
                             " must be above --from-hz = " + std::to_string(f.from_hz));
        } else {
          step.motion = isa::client::stop();
        }
        break;
      case StepKind::kTune: {
        TuningChange& t = step.tuning;
        if (!f.controller.empty()) t.controller = isa::client::parse_controller_kind(f.controller);
        if (!f.demand_source.empty())
          t.demand_source = isa::client::parse_demand_source(f.demand_source);
        if (!std::isnan(f.lambda_hz)) t.lambda_rad_s = rad_s_from_hz("--lambda-hz", f.lambda_hz);
        if (!std::isnan(f.eta_m_s3)) t.eta_m_s3 = finite("--eta-m-s3", f.eta_m_s3);
        if (!std::isnan(f.gain_bound)) t.gain_bound = finite("--gain-bound", f.gain_bound);
        if (!std::isnan(f.g_factor)) t.g_factor = finite("--g-factor", f.g_factor);
        if (!std::isnan(f.damping_ratio))
          t.damping_ratio = finite("--damping-ratio", f.damping_ratio);
        if (!std::isnan(f.phase_margin_deg))
          t.phase_margin_rad = rad_from_deg("--phase-margin-deg", f.phase_margin_deg);
        if (!f.dual_gain.empty()) t.dual_gain_compensation = f.dual_gain == "on";
        if (!t.controller && !t.demand_source && !t.changes_smc() && !t.changes_linear())
          throw UsageError("tune: nothing to change (give --controller, --lambda-hz, ...)");
        break;
      }
      case StepKind::kWatch:
        step.watch_duration_s = non_negative_s("--duration-s", f.watch_duration_s);
        break;
      default:
        break;
    }
    return step;
  }
  return std::nullopt;
}

Step parse_step(const std::string& text) {
  CLI::App app{"isactl run step"};
  StepCommands commands(app);
  app.require_subcommand(1, 1);
  try {
    app.parse(text, false);
  } catch (const CLI::ParseError& e) {
    throw UsageError("run step \"" + text + "\": " + e.what());
  }
  try {
    return *commands.step_of();
  } catch (const UsageError& e) {
    throw UsageError("run step \"" + text + "\": " + e.what());
  }
}

}  // namespace isactl
