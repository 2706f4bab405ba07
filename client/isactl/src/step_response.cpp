#include "step_response.hpp"

#include <cmath>
#include <cstdio>

namespace isactl {

namespace {

StepAnalysis without(std::string why) {
  return {std::nullopt, std::move(why)};
}

// Samples lost between trace[from] and the end, as a share of the samples the span should hold.
double missing_fraction(const std::vector<TracePoint>& trace, std::size_t from) {
  const std::uint64_t first = trace[from].sequence_number;
  const std::uint64_t last = trace.back().sequence_number;
  if (last <= first) return 0.0;
  const double expected = static_cast<double>(last - first + 1);
  const double received = static_cast<double>(trace.size() - from);
  return std::max(0.0, 1.0 - received / expected);
}

}  // namespace

StepAnalysis analyse_step(const std::vector<TracePoint>& trace, double target_m) {
  if (trace.empty()) return without("no telemetry arrived during the step");
  if (trace.size() < 2) return without("only one telemetry sample arrived during the step");
  std::size_t start = 0;
  while (start + 1 < trace.size() &&
         std::abs(trace[start + 1].demand_m - trace.front().demand_m) <= kDemandDeparture_m)
    ++start;
  if (start + 1 == trace.size()) {
    return without(std::abs(trace.front().demand_m - target_m) <= kDemandDeparture_m
                       ? "the demand sat at the target throughout the telemetry (already there, "
                         "or the telemetry began after the step)"
                       : "the demand never left its starting value in the telemetry");
  }
  const double missing = missing_fraction(trace, start);
  if (missing > kMaxMissingFraction) {
    char why[128];
    std::snprintf(why, sizeof why,
                  "no telemetry for %.0f %% of the step (best-effort samples lost)",
                  missing * 100.0);
    return without(why);
  }

  StepResponse response;
  response.start_m = trace[start].position_m;
  response.target_m = target_m;
  response.step_time_s = trace[start].time_s;
  response.final_error_m = trace.back().position_m - target_m;
  response.missing_fraction = missing;
  std::vector<double> t, y;
  t.reserve(trace.size());
  y.reserve(trace.size());
  for (const TracePoint& p : trace) {
    t.push_back(p.time_s);
    y.push_back(p.position_m);
  }
  response.metrics = isa::signal::step_metrics(t, y, response.step_time_s, response.start_m,
                                               target_m - response.start_m);
  return {response, {}};
}

}  // namespace isactl
