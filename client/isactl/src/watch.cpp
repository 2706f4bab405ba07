// watch: a live one-line view of each watched actuator's latest telemetry, ~10 Hz, until
// Ctrl-C or --duration-s. On a terminal the line is rewritten in place; otherwise (a pipe, a
// file) each refresh is a line of its own. With --json, one JSON object per actuator and
// refresh (JSON lines).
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
  std::uint64_t samples = 0;
  std::uint64_t lost = 0;  // sequence gaps since watching began
};

std::string line_of(const Watched& w) {
  const isa_v2_Telemetry& t = w.latest;
  char text[256];
  std::snprintf(text, sizeof text,
                "%u %-8s pos %8.3f mm  demand %8.3f mm  spool %+7.4f mm  P1 %6.1f  P2 %6.1f  "
                "Ps %6.1f  Pr %5.1f bar  faults %s  lost %llu",
                t.actuator_id, isa::client::to_text(t.state).c_str(), t.piston_position_m * 1e3,
                t.demand_position_m * 1e3, t.spool_position_m * 1e3, t.chamber_pressure_1_Pa / kBar,
                t.chamber_pressure_2_Pa / kBar, t.supply_pressure_Pa / kBar,
                t.return_pressure_Pa / kBar, isa::client::fault_text(t.active_faults).c_str(),
                static_cast<unsigned long long>(w.lost));
  return text;
}

std::string json_of(const Watched& w) {
  const isa_v2_Telemetry& t = w.latest;
  JsonObject o;
  o.unsigned_integer("actuator_id", t.actuator_id)
      .unsigned_integer("sequence_number", t.sequence_number)
      .integer("sample_time_ns", t.sample_time_ns)
      .text("state", isa::client::to_text(t.state))
      .number("piston_position_m", t.piston_position_m)
      .number("demand_position_m", t.demand_position_m)
      .number("spool_position_m", t.spool_position_m)
      .number("chamber_pressure_1_Pa", t.chamber_pressure_1_Pa)
      .number("chamber_pressure_2_Pa", t.chamber_pressure_2_Pa)
      .number("supply_pressure_Pa", t.supply_pressure_Pa)
      .number("return_pressure_Pa", t.return_pressure_Pa)
      .text("active_faults", isa::client::fault_text(t.active_faults))
      .unsigned_integer("lost_samples", w.lost);
  return o.str();
}

}  // namespace

int watch(Context& context, const Step& step) {
  std::vector<std::uint32_t> ids;
  if (context.actuator) ids.push_back(*context.actuator);
  isa::client::TelemetrySubscription telemetry(context.client, ids);
  if (!telemetry.wait_for_service(context.timeout)) {
    std::fprintf(stderr, "isactl: watch: no telemetry writer on domain %d within %.3g s\n",
                 static_cast<int>(context.client.domain()),
                 std::chrono::duration<double>(context.timeout).count());
    return kExitTimeout;
  }
  const bool terminal = !context.json && isatty(STDOUT_FILENO);
  const Clock::time_point end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(step.watch_duration_s));
  Clock::time_point next_refresh = Clock::now() + kRefresh;
  std::map<std::uint32_t, Watched> watched;

  while (!context.interrupted.load() && (step.watch_duration_s == 0.0 || Clock::now() < end)) {
    telemetry.wait(kTelemetryWait);
    for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take()) {
      for (const isa_v2_Telemetry& t : batch) {
        Watched& w = watched[t.actuator_id];
        if (w.samples > 0 && t.sequence_number > w.latest.sequence_number + 1)
          w.lost += t.sequence_number - w.latest.sequence_number - 1;
        w.latest = t;
        ++w.samples;
      }
    }
    if (Clock::now() < next_refresh) continue;
    next_refresh += kRefresh;
    std::string line;
    for (const auto& [id, w] : watched) {
      if (context.json) {
        std::printf("%s\n", json_of(w).c_str());
        continue;
      }
      if (!line.empty()) line += "  |  ";
      line += line_of(w);
    }
    // On a terminal the line is rewritten in place (\r, erase to the end of the line).
    if (!line.empty()) std::printf(terminal ? "\r\033[K%s" : "%s\n", line.c_str());
    std::fflush(stdout);
  }
  if (terminal) std::printf("\n");
  return kExitOk;
}

}  // namespace isactl
