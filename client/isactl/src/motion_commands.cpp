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
#include "isa/sim/metrics.hpp"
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

std::chrono::nanoseconds end_timeout(const Context& context, const isa_v2_MotionCommand& command) {
  return context.timeout +
         std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::duration<double>(isa::client::expected_duration_s(command)));
}

void drain(isa::client::TelemetrySubscription& telemetry, std::vector<TracePoint>& trace,
           std::int64_t& first_ns) {
  for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take()) {
    for (const isa_v2_Telemetry& t : batch) {
      if (trace.empty()) first_ns = t.sample_time_ns;
      trace.push_back({static_cast<double>(t.sample_time_ns - first_ns) * 1e-9, t.piston_position_m,
                       t.demand_position_m});
    }
  }
}

double ms(double s) {
  return s * 1e3;
}

JsonObject step_json(const StepResponse& r) {
  JsonObject o;
  o.number("start_m", r.start_m)
      .number("target_m", r.target_m)
      .number("rise_time_s", r.metrics.rise_time_s)
      .number("settling_time_s", r.metrics.settling_time_s)
      .number("overshoot_pct", r.metrics.overshoot_pct)
      .number("final_error_m", r.final_error_m)
      .boolean("settled", r.metrics.settled);
  return o;
}

std::string step_text(const StepResponse& r) {
  char text[256];
  std::snprintf(text, sizeof text,
                "step %.3f -> %.3f mm: rise (10-90 %%) %.1f ms, settling (2 %%) %.1f ms%s, "
                "overshoot %.1f %%, final error %+.1f um",
                r.start_m * 1e3, r.target_m * 1e3, ms(r.metrics.rise_time_s),
                ms(r.metrics.settling_time_s), r.metrics.settled ? "" : " (not settled)",
                r.metrics.overshoot_pct, r.final_error_m * 1e6);
  return text;
}

std::vector<isa::sim::FrequencyPoint> frequency_points(const isa::client::MotionResult& result) {
  std::vector<isa::sim::FrequencyPoint> points;
  for (const isa::client::SweepPoint& p : result.sweep)
    points.push_back({p.frequency_Hz, p.gain, p.phase_rad});
  isa::sim::unwrap_phase(points);
  return points;
}

void print_sweep(const Context& context, JsonObject& json, const isa::client::MotionResult& r) {
  const std::vector<isa::sim::FrequencyPoint> points = frequency_points(r);
  const std::optional<double> bandwidth = isa::sim::bandwidth_hz(points);
  const std::optional<double> phase_90 =
      isa::sim::phase_crossing_hz(points, -std::numbers::pi / 2.0);
  if (context.json) {
    std::vector<std::string> elements;
    for (const isa::sim::FrequencyPoint& p : points) {
      JsonObject point;
      point.number("frequency_hz", p.frequency_hz)
          .number("gain", p.gain)
          .number("gain_db", p.gain_dB())
          .number("phase_rad", p.phase_rad);
      elements.push_back(point.str());
    }
    json.raw("sweep", json_array(elements))
        .number("bandwidth_hz", bandwidth)
        .number("phase_minus_90_deg_hz", phase_90);
    return;
  }
  std::printf("%14s %10s %12s\n", "frequency [Hz]", "gain [dB]", "phase [deg]");
  for (const isa::sim::FrequencyPoint& p : points)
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
  // Step metrics need the response: subscribed (and matched) before the command goes, so the
  // trace starts before the motion.
  std::optional<isa::client::TelemetrySubscription> telemetry;
  if (is_step(command)) {
    telemetry.emplace(client, std::vector<std::uint32_t>{id});
    if (!telemetry->wait_for_service(context.timeout))
      std::fprintf(stderr, "isactl: no telemetry from actuator %u: no step metrics\n", id);
  }

  isa::client::PendingMotion pending = client.start_motion(id, command, context.timeout);
  const Clock::time_point deadline = Clock::now() + end_timeout(context, command);
  std::vector<TracePoint> trace;
  std::int64_t first_ns = 0;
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
      drain(*telemetry, trace, first_ns);
      client.poll_motion(pending);
    } else {
      client.poll_motion(pending, kResultWait);
    }
    if (!pending.finished()) {
      if (Clock::now() > deadline)
        throw isa::client::TimeoutError(
            step.name + ": not finished within " +
            std::to_string(std::chrono::duration<double>(end_timeout(context, command)).count()) +
            " s");
      continue;
    }
    if (!telemetry || pending.end->code != isa_v2_RESULT_COMPLETED) break;
    if (!tail_end) tail_end = Clock::now() + kSettleTail;
    if (Clock::now() >= *tail_end) break;
  }

  const isa::client::MotionResult& result = pending.accepted() ? *pending.end : pending.first;
  JsonObject json = result_json(step.name, id, result);
  if (!context.json && result.succeeded())
    std::printf("%s\n", result_text(step.name, result).c_str());
  if (result.code == isa_v2_RESULT_COMPLETED && is_step(command)) {
    if (const std::optional<StepResponse> response =
            analyse_step(trace, command.target_position_m)) {
      json.raw("step", step_json(*response).str());
      if (!context.json) std::printf("%s\n", step_text(*response).c_str());
    }
  }
  if (result.code == isa_v2_RESULT_COMPLETED && command.kind == isa_v2_MOTION_SWEEP)
    print_sweep(context, json, result);
  if (context.json) std::printf("%s\n", json.str().c_str());

  if (stopped) return kExitInterrupted;
  if (result.succeeded()) return kExitOk;
  std::fprintf(stderr, "isactl: actuator %u: %s\n", id, result_text(step.name, result).c_str());
  return result.code == isa_v2_RESULT_ABORTED ? kExitAborted : kExitRejected;
}

}  // namespace isactl
