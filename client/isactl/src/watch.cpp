// watch: a live view of each watched actuator's latest telemetry, ~10 Hz, until Ctrl-C or
// --duration-s (counted from the first sample, so a short duration still shows one).
//  - On a terminal: one line, rewritten in place (\r, erase to the end of the line), cut to the
//    terminal's width so that it never wraps (a wrapped line cannot be rewritten in place).
//  - Not a terminal (a pipe, a file): one plain line per refresh.
//  - --json: one JSON object per actuator and refresh (JSON lines).
// Faults: the active ones from the telemetry, and the latched ones from Status (an actuator in
// FAULT whose cause has gone has no active fault but still a latched one).
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <string>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "isa/client/telemetry_subscription.hpp"
#include "isa/client/text.hpp"
#include "json.hpp"

namespace isactl {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr auto kRefresh = 100ms;
constexpr auto kTelemetryWait = 20ms;
constexpr double kBar = 1e5;

struct Watched {
  isa_v2_Telemetry latest{};
  std::uint32_t latched_faults = 0;  // from Status
  std::uint64_t samples = 0;
  std::uint64_t lost = 0;  // sequence gaps since watching began
};

std::string faults_of(const Watched& w) {
  std::string text = isa::client::fault_text(w.latest.active_faults);
  if (w.latched_faults != w.latest.active_faults)
    text += " (latched " + isa::client::fault_text(w.latched_faults) + ")";
  return text;
}

std::string text_line_of(const Watched& w) {
  const isa_v2_Telemetry& t = w.latest;
  char text[320];
  std::snprintf(text, sizeof text,
                "%u %-8s pos %8.3f mm  demand %8.3f mm  spool %+7.4f mm  P1 %6.1f  P2 %6.1f  "
                "Ps %6.1f  Pr %5.1f bar  faults %s  lost %llu",
                t.actuator_id, isa::client::to_text(t.state).c_str(), t.piston_position_m * 1e3,
                t.demand_position_m * 1e3, t.spool_position_m * 1e3, t.chamber_pressure_1_Pa / kBar,
                t.chamber_pressure_2_Pa / kBar, t.supply_pressure_Pa / kBar,
                t.return_pressure_Pa / kBar, faults_of(w).c_str(),
                static_cast<unsigned long long>(w.lost));
  return text;
}

Json json_of(const Watched& w) {
  const isa_v2_Telemetry& t = w.latest;
  return {{"actuator_id", t.actuator_id},
          {"sequence_number", t.sequence_number},
          {"sample_time_ns", t.sample_time_ns},
          {"state", isa::client::to_text(t.state)},
          {"piston_position_m", t.piston_position_m},
          {"demand_position_m", t.demand_position_m},
          {"spool_position_m", t.spool_position_m},
          {"chamber_pressure_1_Pa", t.chamber_pressure_1_Pa},
          {"chamber_pressure_2_Pa", t.chamber_pressure_2_Pa},
          {"supply_pressure_Pa", t.supply_pressure_Pa},
          {"return_pressure_Pa", t.return_pressure_Pa},
          {"active_faults", isa::client::fault_text(t.active_faults)},
          {"latched_faults", isa::client::fault_text(w.latched_faults)},
          {"lost_samples", w.lost}};
}

// The terminal's width in columns (80 if it does not say).
std::size_t terminal_columns() {
  winsize size{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

void take(isa::client::TelemetrySubscription& telemetry, std::map<std::uint32_t, Watched>& seen) {
  for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take()) {
    for (const isa_v2_Telemetry& t : batch) {
      Watched& w = seen[t.actuator_id];
      if (w.samples > 0 && t.sequence_number > w.latest.sequence_number + 1)
        w.lost += t.sequence_number - w.latest.sequence_number - 1;
      w.latest = t;
      ++w.samples;
    }
  }
}

void show(Context& context, std::map<std::uint32_t, Watched>& seen, bool terminal) {
  for (const isa::client::ActuatorInfo& info : context.client.actuators())
    if (auto it = seen.find(info.status.actuator_id); it != seen.end())
      it->second.latched_faults = info.status.latched_faults;
  std::string line;
  for (const auto& [id, w] : seen) {
    if (context.json) {
      std::printf("%s\n", isactl::line_of(json_of(w)).c_str());
      continue;
    }
    if (!line.empty()) line += "  |  ";
    line += text_line_of(w);
  }
  if (terminal) {
    const std::size_t columns = terminal_columns();
    if (line.size() >= columns) line.resize(columns - 1);
    std::printf("\r\033[K%s", line.c_str());
  } else if (!line.empty()) {
    std::printf("%s\n", line.c_str());
  }
  std::fflush(stdout);
}

}  // namespace

int watch(Context& context, const Step& step) {
  std::vector<std::uint32_t> ids;
  if (context.actuator) {
    context.client.require_actuator(*context.actuator, context.timeout);  // else exit 5
    ids.push_back(*context.actuator);
  }
  isa::client::TelemetrySubscription telemetry(context.client, ids);
  const auto no_telemetry = [&](const char* what) {
    std::fprintf(stderr, "isactl: watch: %s on domain %d within %.3g s\n", what,
                 static_cast<int>(context.client.domain()),
                 std::chrono::duration<double>(context.timeout).count());
    return kExitTimeout;
  };
  if (!telemetry.wait_for_service(context.timeout)) return no_telemetry("no telemetry writer");
  std::map<std::uint32_t, Watched> seen;
  const Clock::time_point first_deadline = Clock::now() + context.timeout;
  while (seen.empty() && !context.interrupted.load() && Clock::now() < first_deadline) {
    telemetry.wait(kTelemetryWait);
    take(telemetry, seen);
  }
  if (seen.empty()) return context.interrupted.load() ? kExitOk : no_telemetry("no telemetry");

  const bool terminal = !context.json && isatty(STDOUT_FILENO);
  const Clock::time_point end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(step.watch_duration_s));
  show(context, seen, terminal);
  Clock::time_point next_refresh = Clock::now() + kRefresh;
  while (!context.interrupted.load() && (step.watch_duration_s == 0.0 || Clock::now() < end)) {
    telemetry.wait(kTelemetryWait);
    take(telemetry, seen);
    if (Clock::now() < next_refresh) continue;
    next_refresh += kRefresh;
    show(context, seen, terminal);
  }
  show(context, seen, terminal);  // the state at the end
  if (terminal) std::printf("\n");
  return kExitOk;
}

}  // namespace isactl
