// isactl: command-line client of the ISA actuator service (client/README.md).
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <vector>

#include "arguments.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "isa/client/errors.hpp"
#include "isa/client/identity.hpp"
#include "isa/client/results.hpp"
#include "step_parser.hpp"

namespace {

using namespace isactl;

std::atomic<bool> g_interrupted{false};

void on_signal(int) {
  g_interrupted.store(true);
}

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// "isactl: <step>: <message>": the messages themselves carry no command prefix.
int fail(int code, const std::string& step, const char* message) {
  std::fprintf(stderr, "isactl: %s%s%s\n", step.c_str(), step.empty() ? "" : ": ", message);
  return code;
}

// Runs the steps in order, stopping at the first that fails, or after the one Ctrl-C ended
// (a watch ends that way); library errors become exit codes.
int run_steps(Context& context, const std::vector<Step>& steps) {
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& step = steps[i];
    try {
      const int code = execute(context, step);
      if (code != kExitOk) return code;
      if (context.interrupted.load() && i + 1 < steps.size()) return kExitInterrupted;
    } catch (const UsageError& e) {
      return fail(kExitUsage, step.name, e.what());
    } catch (const isa::client::UnknownActuatorError& e) {
      return fail(kExitUnknownActuator, step.name, e.what());
    } catch (const isa::client::TimeoutError& e) {
      return fail(kExitTimeout, step.name, e.what());
    } catch (const isa::client::RejectedError& e) {
      return fail(e.code() == isa_v2_RESULT_ABORTED ? kExitAborted : kExitRejected, step.name,
                  e.what());
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "isactl: command-line client of the ISA actuator service.\n"
      "Exit codes: 0 ok, 1 error, 2 usage, 3 rejected by the service, 4 timeout / no service,\n"
      "5 unknown actuator, 6 motion aborted, 130 interrupted."};
  // The global flags may also come after the command (`isactl status --actuator 1`): every
  // command passes the flags it does not know on to here.
  app.fallthrough();
  dds_domainid_t domain = 0;
  long long actuator = 0;
  std::string timeout_s = "5";
  bool json = false;
  bool claim = false;
  app.add_option("--domain", domain, "DDS domain id of the service (its dds.domain_id)")
      ->check(CLI::Range(0u, 232u))
      ->capture_default_str();
  CLI::Option* actuator_option = app.add_option(
      "--actuator", actuator, "actuator_id the command is for (1..2147483647, as the service's)");
  app.add_option("--timeout-s", timeout_s,
                 "how long to wait for each answer from the service [s], in (0, 3600)")
      ->capture_default_str();
  app.add_flag("--json", json, "machine-readable output (list, status, results, sweep, watch)");
  app.add_flag("--claim", claim, "claim command rights before the command(s), release after");
  StepCommands commands(app);
  std::vector<std::string> step_texts;
  CLI::App* run = app.add_subcommand(
      "run",
      "several commands in one process (one client, so one claim): run claim enable "
      "activate \"move --to-mm 50\" \"step --to-mm 54\"");
  run->add_option("steps", step_texts, "commands, each one argument")->required();
  app.require_subcommand(1, 1);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }

  std::vector<Step> steps;
  double timeout = 0.0;
  std::optional<std::uint32_t> actuator_id;
  try {
    timeout = positive_s_below("--timeout-s", number_of("--timeout-s", timeout_s), 3600.0);
    if (actuator_option->count() > 0) actuator_id = actuator_id_of("--actuator", actuator);
    if (run->parsed()) {
      for (const std::string& text : step_texts) steps.push_back(parse_step(text));
    } else {
      steps.push_back(*commands.step_of());
    }
  } catch (const UsageError& e) {
    return fail(kExitUsage, "", e.what());
  }
  if (claim) {
    Step claim_step;
    claim_step.name = "claim";
    claim_step.kind = StepKind::kClaim;
    Step release_step;
    release_step.name = "release";
    release_step.kind = StepKind::kRelease;
    steps.insert(steps.begin(), claim_step);
    steps.push_back(release_step);
  }

  install_signal_handlers();
  try {
    isa::client::Client client(domain, isa::client::default_client_name("isactl"));
    Context context{
        .client = client,
        .actuator = actuator_id,
        .timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(timeout)),
        .json = json,
        .interrupted = g_interrupted,
    };
    return run_steps(context, steps);
  } catch (const std::exception& e) {
    return fail(kExitError, "", e.what());
  }
}
