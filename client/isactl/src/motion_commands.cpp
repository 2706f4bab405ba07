// move, step, sine, sweep, stop: send, wait for ACCEPTED, then for the end while watching the
// actuator's telemetry; print the step metrics (move, step) or the frequency response (sweep).
// Ctrl-C during a motion sends a MOTION_STOP and waits for the piston to come to rest.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "isa/client/errors.hpp"
#include "isa/client/telemetry_subscription.hpp"
#include "isa/client/text.hpp"
#include "isa/signal/frequency_response.hpp"
#include "output.hpp"
#include "step_response.hpp"

namespace isactl {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// After COMPLETED, how much more of the response to watch: the 2 % settling of a step may come
// after the demand arrived (the service may report a move complete when its demand ends).
constexpr auto kSettleTail = 300ms;
constexpr auto kTelemetryWait = 20ms;
constexpr auto kResultWait = 50ms;  // between looks at Ctrl-C while a motion runs

bool is_step(const isa_v2_MotionCommand& command) {
  return command.kind == isa_v2_MOTION_MOVE_TO || command.kind == isa_v2_MOTION_STEP;
}

// The wait for a motion's end: its own expected duration (a move's from where it starts) plus
// --timeout-s.
std::chrono::nanoseconds end_timeout(const Context& context, const isa_v2_MotionCommand& command,
                                     std::optional<double> start_position_m) {
  return context.timeout +
         std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(
             isa::client::expected_duration_s(command, start_position_m)));
}

// What the telemetry showed while a motion ran: the trace for the step metrics, and whether
// the actuator went to FAULT (a step can be COMPLETED as a demand and still end in a fault).
struct Watched {
  std::vector<TracePoint> trace;
  std::int64_t first_ns = 0;
  std::optional<isa_v2_Telemetry> latest;
  std::uint32_t faults = 0;  // active fault bits seen in FAULT
  bool faulted = false;
};

void drain(isa::client::TelemetrySubscription& telemetry, Watched& watched) {
  for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take()) {
    for (const isa_v2_Telemetry& t : batch) {
      if (watched.trace.empty()) watched.first_ns = t.sample_time_ns;
      watched.trace.push_back({static_cast<double>(t.sample_time_ns - watched.first_ns) * 1e-9,
                               t.piston_position_m, t.demand_position_m, t.sequence_number});
      if (t.state == isa_v2_STATE_FAULT) {
        watched.faulted = true;
        watched.faults |= t.active_faults;
      }
      watched.latest = t;
    }
  }
}

// Waits (up to `timeout`) for the first sample, so the trace starts before the motion does
// (a subscription matched is not yet a sample received: on a loaded host the first samples
// can take longer than the command).
void wait_first_sample(isa::client::TelemetrySubscription& telemetry, Watched& watched,
                       std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (!watched.latest && Clock::now() < deadline) {
    telemetry.wait(kTelemetryWait);
    drain(telemetry, watched);
  }
}

// A duration in ms, or "not reached" where the metric has no value (NaN: a crossing the
// response never made).
std::string ms_text(double s) {
  if (!std::isfinite(s)) return "not reached";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f ms", s * 1e3);
  return text;
}

Json step_json(const StepResponse& r) {
  return {{"start_m", r.start_m},
          {"target_m", r.target_m},
          {"rise_time_s", number_or_null(r.metrics.rise_time_s)},
          {"settling_time_s", number_or_null(r.metrics.settling_time_s)},
          {"overshoot_pct", number_or_null(r.metrics.overshoot_pct)},
          {"final_error_m", r.final_error_m},
          {"settled", r.metrics.settled},
          {"telemetry_lost_pct", r.missing_fraction * 100.0}};
}

std::string step_text(const StepResponse& r) {
  char text[256];
  std::snprintf(text, sizeof text,
                "step %.3f -> %.3f mm: rise (10-90 %%) %s, settling (2 %%) %s%s, "
                "overshoot %.1f %%, final error %+.1f um",
                r.start_m * 1e3, r.target_m * 1e3, ms_text(r.metrics.rise_time_s).c_str(),
                ms_text(r.metrics.settling_time_s).c_str(),
                r.metrics.settled ? "" : " (not settled)", r.metrics.overshoot_pct,
                r.final_error_m * 1e6);
  std::string out = text;
  if (r.missing_fraction > 0.0) {
    std::snprintf(text, sizeof text, " (%.0f %% of the telemetry lost)",
                  r.missing_fraction * 100.0);
    out += text;
  }
  return out;
}

// "following_error (FAULT: following error 78.5 mm > 5 mm)": the faults and why, from Status.
std::string fault_reason(Context& context, std::uint32_t id, std::uint32_t seen_faults) {
  std::string text = isa::client::fault_text(seen_faults);
  if (const std::optional<isa_v2_Status> status =
          context.client.wait_for_status(id, std::chrono::milliseconds(500))) {
    if (status->latched_faults != 0) text = isa::client::fault_text(status->latched_faults);
    text += ": " + isa::client::text_of(status->transition_reason);
  }
  return text;
}

std::vector<isa::signal::FrequencyPoint> frequency_points(const isa::client::MotionResult& result) {
  std::vector<isa::signal::FrequencyPoint> points;
  for (const isa::client::SweepPoint& p : result.sweep)
    points.push_back({p.frequency_Hz, p.gain, p.phase_rad});
  isa::signal::unwrap_phase(points);
  return points;
}

void print_sweep(const Context& context, Json& json, const isa::client::MotionResult& r) {
  const std::vector<isa::signal::FrequencyPoint> points = frequency_points(r);
  const std::optional<double> bandwidth = isa::signal::bandwidth_hz(points);
  const std::optional<double> phase_90 =
      isa::signal::phase_crossing_hz(points, -std::numbers::pi / 2.0);
  if (context.json) {
    Json sweep = Json::array();
    for (const isa::signal::FrequencyPoint& p : points)
      sweep.push_back({{"frequency_hz", p.frequency_hz},
                       {"gain", p.gain},
                       {"gain_db", number_or_null(p.gain_dB())},
                       {"phase_rad", p.phase_rad}});
    json["sweep"] = sweep;
    json["bandwidth_hz"] = number_or_null(bandwidth);
    json["phase_minus_90_deg_hz"] = number_or_null(phase_90);
    return;
  }
  std::printf("%14s %10s %12s\n", "frequency [Hz]", "gain [dB]", "phase [deg]");
  for (const isa::signal::FrequencyPoint& p : points)
    std::printf("%14.3f %10.2f %12.1f\n", p.frequency_hz, p.gain_dB(),
                p.phase_rad * 180.0 / std::numbers::pi);
  const auto show = [](const char* what, std::optional<double> hz) {
    if (hz) {
      std::printf("%s: %.1f Hz\n", what, *hz);
    } else {
      std::printf("%s: not reached in the sweep's range\n", what);
    }
  };
  show("-3 dB bandwidth", bandwidth);
  show("-90 deg phase", phase_90);
}

}  // namespace

int run_motion(Context& context, const Step& step) {
  const std::uint32_t id = *context.actuator;
  const isa_v2_MotionCommand& command = step.motion;
  isa::client::Client& client = context.client;
  // The response (step metrics) and any fault need the telemetry: subscribed, matched and a
  // first sample in before the command goes, so the trace starts before the motion.
  std::optional<isa::client::TelemetrySubscription> telemetry;
  Watched watched;
  if (is_step(command)) {
    telemetry.emplace(client, std::vector<std::uint32_t>{id});
    if (telemetry->wait_for_service(context.timeout))
      wait_first_sample(*telemetry, watched, context.timeout);
  }
  const std::optional<double> start_m =
      watched.latest ? std::optional<double>(watched.latest->piston_position_m) : std::nullopt;

  isa::client::PendingMotion pending = client.start_motion(id, command, context.timeout);
  const std::chrono::nanoseconds end_wait = end_timeout(context, command, start_m);
  const Clock::time_point deadline = Clock::now() + end_wait;
  bool stopped = false;
  std::optional<Clock::time_point> tail_end;
  while (pending.accepted()) {
    if (context.interrupted.load() && !stopped && command.kind != isa_v2_MOTION_STOP) {
      std::fprintf(stderr, "isactl: interrupted: stopping the motion\n");
      client.run_motion(id, isa::client::stop(), context.timeout, context.timeout);
      stopped = true;
    }
    if (telemetry) {
      telemetry->wait(kTelemetryWait);
      drain(*telemetry, watched);
      client.poll_motion(pending);
    } else {
      client.poll_motion(pending, kResultWait);
    }
    if (!pending.finished()) {
      if (Clock::now() > deadline)
        throw isa::client::TimeoutError(
            "not finished within " +
            std::to_string(std::chrono::duration<double>(end_wait).count()) +
            " s (its expected duration plus --timeout-s)");
      continue;
    }
    if (!telemetry || pending.end->code != isa_v2_RESULT_COMPLETED) break;
    if (!tail_end) tail_end = Clock::now() + kSettleTail;
    if (Clock::now() >= *tail_end) break;
  }

  const isa::client::MotionResult& result = pending.accepted() ? *pending.end : pending.first;
  // A motion that ends in FAULT failed, whatever the demand did: no metrics (they would
  // describe the fault), the fault and its reason instead.
  const bool faulted = result.code == isa_v2_RESULT_COMPLETED && watched.faulted;
  Json json = result_json(step.name, id, result);
  if (faulted) {
    const std::string reason = fault_reason(context, id, watched.faults);
    json["code"] = "fault";
    json["reason"] = reason;
    if (context.json) std::printf("%s\n", line_of(json).c_str());
    std::fprintf(stderr, "isactl: actuator %u: %s: the actuator went to FAULT: %s\n", id,
                 step.name.c_str(), reason.c_str());
    return kExitAborted;
  }
  if (!context.json && result.succeeded())
    std::printf("%s\n", result_text(step.name, result).c_str());
  if (result.code == isa_v2_RESULT_COMPLETED && is_step(command)) {
    const StepAnalysis analysis =
        telemetry ? analyse_step(watched.trace, command.target_position_m)
                  : StepAnalysis{std::nullopt, "no telemetry from the actuator"};
    if (analysis.response) {
      json["step"] = step_json(*analysis.response);
      if (!context.json) std::printf("%s\n", step_text(*analysis.response).c_str());
    } else {
      json["step_metrics_missing"] = analysis.why_not;
      if (!context.json) std::printf("no step metrics: %s\n", analysis.why_not.c_str());
    }
  }
  if (result.code == isa_v2_RESULT_COMPLETED && command.kind == isa_v2_MOTION_SWEEP)
    print_sweep(context, json, result);
  if (context.json) std::printf("%s\n", line_of(json).c_str());

  if (stopped) return kExitInterrupted;
  if (result.succeeded()) return kExitOk;
  std::fprintf(stderr, "isactl: actuator %u: %s\n", id, result_text(step.name, result).c_str());
  return result.code == isa_v2_RESULT_ABORTED ? kExitAborted : kExitRejected;
}

}  // namespace isactl
