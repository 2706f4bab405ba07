#include "step_parser.hpp"

#include <cmath>
#include <vector>

#include "arguments.hpp"
#include "isa/client/motion.hpp"
#include "isa/client/text.hpp"

namespace isactl {

namespace {

namespace ranges = isa::idl::ranges;

constexpr long long kMaxSweepPoints = isa_v2_MAX_SWEEP_POINTS;
constexpr long long kMaxCycles = 1000;  // the service's bound

// Shown under every command's help: the global flags may come before or after the command.
constexpr const char* kGlobalFlagsHelp =
    "Global flags (before or after the command): --domain D, --actuator ID (1..2147483647), "
    "--timeout-s S, --json, --claim (see isactl --help)";

// What each state command does (isa_v2.idl StateCommandKind), for its help.
constexpr std::pair<const char*, const char*> kStateCommands[] = {
    {"enable", "state command: DISABLED -> HOLD (loop closed on the position there)"},
    {"hold", "state command: ACTIVE -> STOPPING (decelerate) -> HOLD"},
    {"activate", "state command: HOLD -> ACTIVE (motions and setpoints accepted)"},
    {"disable", "state command: HOLD / ACTIVE / STOPPING -> DISABLED (valve to null)"},
    {"quick-stop", "state command: ACTIVE -> STOPPING (fastest deceleration) -> HOLD"},
    {"reset", "state command: FAULT -> DISABLED, once every fault cause is gone"},
};

double number(std::string_view flag, const std::optional<std::string>& text, double absent) {
  return text ? number_of(flag, *text) : absent;
}
std::optional<double> given(std::string_view flag, const std::optional<std::string>& text) {
  if (!text) return std::nullopt;
  return number_of(flag, *text);
}

}  // namespace

// The raw flag values in the user's units; converted by step_of().
struct StepCommands::Flags {
  struct Command {
    CLI::App* app;
    StepKind kind;
  };
  std::vector<Command> commands;

  // Numbers are taken as text and converted by number_of(), which refuses NaN, inf and
  // malformed text naming the flag; nullopt: the flag was not given.
  using Number = std::optional<std::string>;
  Number to_mm;
  Number max_velocity_mm_s, max_acceleration_mm_s2, max_jerk_mm_s3;
  Number centre_mm, amplitude_mm, frequency_hz, duration_s;
  Number from_hz, to_hz;
  long long points = 0;
  long long settle_cycles = isa::client::kDefaultSettleCycles;
  long long measure_cycles = isa::client::kDefaultMeasureCycles;

  std::string controller, demand_source, dual_gain;
  Number lambda_hz, eta_m_s3, gain_bound, g_factor;
  Number damping_ratio, phase_margin_deg;

  Number watch_duration_s;

  CLI::App* add(CLI::App& app, const std::string& name, const std::string& help, StepKind kind) {
    CLI::App* command = app.add_subcommand(name, help);
    command->footer(kGlobalFlagsHelp);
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
  for (const auto& [name, help] : kStateCommands) f.add(app, name, help, StepKind::kStateCommand);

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
  f.add(app, "stop-all",
        "all-stop of every actuator on the domain (no claim needed): each goes through "
        "QUICK_STOP to HOLD; prints every actuator's answer",
        StepKind::kAllStop);
  f.add(app, "estop",
        "all-stop of --actuator (no claim needed): QUICK_STOP to HOLD; prints the answer",
        StepKind::kAllStop);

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
              position_m_from_mm("--to-mm", number("--to-mm", f.to_mm, 0.0)),
              non_negative_m_from_mm("--max-velocity-mm-s",
                                     number("--max-velocity-mm-s", f.max_velocity_mm_s, 0.0)),
              non_negative_m_from_mm(
                  "--max-acceleration-mm-s2",
                  number("--max-acceleration-mm-s2", f.max_acceleration_mm_s2, 0.0)),
              non_negative_m_from_mm("--max-jerk-mm-s3",
                                     number("--max-jerk-mm-s3", f.max_jerk_mm_s3, 0.0)));
        } else if (step.name == "step") {
          step.motion =
              isa::client::step_to(position_m_from_mm("--to-mm", number("--to-mm", f.to_mm, 0.0)));
        } else if (step.name == "sine") {
          step.motion = isa::client::sine(
              position_m_from_mm("--centre-mm", number("--centre-mm", f.centre_mm, 0.0)),
              positive_m_from_mm("--amplitude-mm", number("--amplitude-mm", f.amplitude_mm, 0.0)),
              positive_hz("--frequency-hz", number("--frequency-hz", f.frequency_hz, 0.0)),
              non_negative_s("--duration-s", number("--duration-s", f.duration_s, 0.0)));
        } else if (step.name == "sweep") {
          const double from_hz = positive_hz("--from-hz", number("--from-hz", f.from_hz, 0.0));
          const double to_hz = positive_hz("--to-hz", number("--to-hz", f.to_hz, 0.0));
          step.motion = isa::client::sweep(
              position_m_from_mm("--centre-mm", number("--centre-mm", f.centre_mm, 0.0)),
              positive_m_from_mm("--amplitude-mm", number("--amplitude-mm", f.amplitude_mm, 0.0)),
              from_hz, to_hz, count_in("--points", f.points, 2, kMaxSweepPoints),
              count_in("--settle-cycles", f.settle_cycles, 0, kMaxCycles),
              count_in("--measure-cycles", f.measure_cycles, 1, kMaxCycles));
          if (!(to_hz > from_hz))
            throw UsageError("--to-hz = " + *f.to_hz + " must be above --from-hz = " + *f.from_hz);
        } else {
          step.motion = isa::client::stop();
        }
        break;
      case StepKind::kTune: {
        TuningChange& t = step.tuning;
        if (!f.controller.empty()) t.controller = isa::client::parse_controller_kind(f.controller);
        if (!f.demand_source.empty())
          t.demand_source = isa::client::parse_demand_source(f.demand_source);
        if (auto hz = given("--lambda-hz", f.lambda_hz))
          t.lambda_rad_s = lambda_rad_s_from_hz("--lambda-hz", *hz);
        if (auto eta = given("--eta-m-s3", f.eta_m_s3))
          t.eta_m_s3 = within("--eta-m-s3", *eta, ranges::kSmcEta_m_s3, "m/s^3");
        if (auto b = given("--gain-bound", f.gain_bound))
          t.gain_bound = within("--gain-bound", *b, ranges::kSmcGainBound);
        if (auto g = given("--g-factor", f.g_factor))
          t.g_factor = within("--g-factor", *g, ranges::kSmcGFactor);
        if (auto zeta = given("--damping-ratio", f.damping_ratio))
          t.damping_ratio = within("--damping-ratio", *zeta, ranges::kLinearDampingRatio);
        if (auto deg = given("--phase-margin-deg", f.phase_margin_deg))
          t.phase_margin_rad =
              rad_from_deg("--phase-margin-deg", *deg, ranges::kLinearPhaseMargin_rad);
        if (!f.dual_gain.empty()) t.dual_gain_compensation = f.dual_gain == "on";
        if (!t.controller && !t.demand_source && !t.changes_smc() && !t.changes_linear())
          throw UsageError("nothing to change (give --controller, --lambda-hz, ...)");
        break;
      }
      case StepKind::kWatch:
        step.watch_duration_s =
            non_negative_s("--duration-s", number("--duration-s", f.watch_duration_s, 0.0));
        break;
      default:
        break;
    }
    return step;
  }
  return std::nullopt;
}

bool StepCommands::knows(const std::string& name) const {
  for (const Flags::Command& command : flags_->commands)
    if (command.app->get_name() == name) return true;
  return false;
}

std::string StepCommands::names() const {
  std::string text;
  for (const Flags::Command& command : flags_->commands)
    text += (text.empty() ? "" : ", ") + command.app->get_name();
  return text;
}

Step parse_step(const std::string& text) {
  CLI::App app{"isactl run step"};
  StepCommands commands(app);
  app.require_subcommand(1, 1);
  const std::size_t begin = text.find_first_not_of(" \t");
  const std::string command = begin == std::string::npos
                                  ? ""
                                  : text.substr(begin, text.find_first_of(" \t", begin) - begin);
  if (!commands.knows(command))
    throw UsageError("run step \"" + text + "\": unknown command \"" + command +
                     "\" (commands: " + commands.names() + ")");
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
