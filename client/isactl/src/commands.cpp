#include "commands.hpp"

#include <cstdio>
#include <string>

#include "arguments.hpp"
#include "exit_codes.hpp"
#include "isa/client/errors.hpp"
#include "isa/client/text.hpp"
#include "isa/client/tuning.hpp"
#include "output.hpp"

namespace isactl {

namespace {

using namespace std::chrono_literals;
using isa::client::ActuatorInfo;

// After the last new actuator (or new publisher of one) appeared, how long list waits for more:
// longer than the services' Status period (0.5 s), so that two services publishing one id
// (keep-last 1: their Status replace each other in the reader) are both seen.
constexpr auto kDiscoveryQuiet = 700ms;

std::uint32_t actuator_of(const Context& context, const Step& step) {
  if (!context.actuator) throw UsageError("--actuator <id> is required by " + step.name);
  return *context.actuator;
}

void print(const std::string& text) {
  std::fputs(text.c_str(), stdout);
}
void print_line(const std::string& text) {
  std::printf("%s\n", text.c_str());
}

// Prints the result; a rejection is an error: its code and reason go to stderr too.
int report(const Context& context, const Step& step, std::uint32_t actuator_id,
           const isa::client::RequestResult& result, const Json& json, const std::string& text) {
  if (context.json) {
    print_line(line_of(json));
  } else if (result.succeeded()) {
    print_line(text);
  }
  if (result.succeeded()) return kExitOk;
  std::fprintf(stderr, "isactl: actuator %u: %s\n", actuator_id,
               result_text(step.name, result).c_str());
  return kExitRejected;
}

int list(Context& context) {
  const std::vector<ActuatorInfo> actuators =
      context.client.discover(context.timeout, kDiscoveryQuiet);
  if (actuators.empty()) {
    std::fprintf(stderr,
                 "isactl: no actuator on domain %d: no Status from any service within %.3g s\n",
                 static_cast<int>(context.client.domain()),
                 std::chrono::duration<double>(context.timeout).count());
    return kExitTimeout;
  }
  print(context.json ? list_json(actuators) + "\n" : list_text(actuators));
  return kExitOk;
}

int status(Context& context, std::uint32_t id) {
  ActuatorInfo info;
  info.status = context.client.require_actuator(id, context.timeout);
  info.ownership = context.client.ownership(id);
  for (const ActuatorInfo& seen : context.client.actuators())
    if (seen.status.actuator_id == id) info = seen;
  print(context.json ? status_json(info) + "\n" : status_text(info));
  return kExitOk;
}

int ownership(Context& context, const Step& step, std::uint32_t id) {
  const bool claim = step.kind == StepKind::kClaim;
  const isa::client::OwnershipResult r = claim ? context.client.claim(id, context.timeout)
                                               : context.client.release(id, context.timeout);
  Json json = result_json(step.name, id, r);
  json["owner_client_id"] = r.owner_client_id;
  json["owner"] = r.owner_name;
  const std::string text =
      claim ? "claimed actuator " + std::to_string(id) + " as " + context.client.name()
            : "released actuator " + std::to_string(id);
  return report(context, step, id, r, json, text);
}

int state_command(Context& context, const Step& step, std::uint32_t id) {
  const isa::client::StateCommandResult r =
      context.client.command(id, step.state_command, context.timeout);
  Json json = result_json(step.name, id, r);
  json["state_before"] = isa::client::to_text(r.state_before);
  json["state_after"] = isa::client::to_text(r.state_after);
  const std::string text = step.name + ": " + isa::client::to_text(r.state_before) + " -> " +
                           isa::client::to_text(r.state_after);
  return report(context, step, id, r, json, text);
}

isa_v2_TuningRequest apply(const TuningChange& change, isa_v2_TuningRequest request) {
  if (change.controller) request.controller_kind = *change.controller;
  if (change.demand_source) request.demand_source = *change.demand_source;
  request.has_smc = change.changes_smc();
  if (change.lambda_rad_s) request.smc.lambda_rad_s = *change.lambda_rad_s;
  if (change.eta_m_s3) request.smc.eta_m_s3 = *change.eta_m_s3;
  if (change.gain_bound) request.smc.gain_bound = *change.gain_bound;
  if (change.g_factor) request.smc.g_factor = *change.g_factor;
  request.has_linear = change.changes_linear();
  if (change.damping_ratio) request.linear.damping_ratio = *change.damping_ratio;
  if (change.phase_margin_rad) request.linear.phase_margin_rad = *change.phase_margin_rad;
  if (change.dual_gain_compensation)
    request.linear.dual_gain_compensation = *change.dual_gain_compensation;
  return request;
}

int tune(Context& context, const Step& step, std::uint32_t id) {
  const isa_v2_Status status = context.client.require_actuator(id, context.timeout);
  const isa_v2_TuningRequest request = apply(step.tuning, isa::client::tuning_from(status));
  const isa::client::TuningResult r = context.client.tune(id, request, context.timeout);
  Json json = result_json(step.name, id, r);
  json["controller"] = isa::client::to_text(request.controller_kind);
  json["demand_source"] = isa::client::to_text(request.demand_source);
  json["smc_lambda_rad_s"] = request.smc.lambda_rad_s;
  return report(context, step, id, r, json,
                "tune: accepted (" + isa::client::to_text(request.controller_kind) + ", " +
                    isa::client::to_text(request.demand_source) + ")");
}

// stop-all / estop: every answer printed; exit 0 when all are accepted, else 3 (rejected).
int all_stop(Context& context, const Step& step) {
  const std::uint32_t target =
      step.name == "estop" ? actuator_of(context, step) : isa_v2_ALL_ACTUATORS;
  int code = kExitOk;
  for (const isa::client::AllStopResult& r : context.client.all_stop(target, context.timeout)) {
    Json json = result_json(step.name, r.actuator_id, r);
    json["state_before"] = isa::client::to_text(r.state_before);
    json["state_after"] = isa::client::to_text(r.state_after);
    const std::string text = step.name + ": actuator " + std::to_string(r.actuator_id) + " " +
                             isa::client::to_text(r.state_before) + " -> " +
                             isa::client::to_text(r.state_after) +
                             (r.reason.empty() ? "" : " (" + r.reason + ")");
    if (report(context, step, r.actuator_id, r, json, text) != kExitOk) code = kExitRejected;
  }
  return code;
}

}  // namespace

int execute(Context& context, const Step& step) {
  switch (step.kind) {
    case StepKind::kList:
      return list(context);
    case StepKind::kWatch:
      return watch(context, step);
    case StepKind::kStatus:
      return status(context, actuator_of(context, step));
    case StepKind::kClaim:
    case StepKind::kRelease:
      return ownership(context, step, actuator_of(context, step));
    case StepKind::kStateCommand:
      return state_command(context, step, actuator_of(context, step));
    case StepKind::kTune:
      return tune(context, step, actuator_of(context, step));
    case StepKind::kMotion:
      actuator_of(context, step);
      return run_motion(context, step);
    case StepKind::kAllStop:
      return all_stop(context, step);
  }
  return kExitError;
}

}  // namespace isactl
