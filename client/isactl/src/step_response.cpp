#include "step_response.hpp"

#include <cmath>

namespace isactl {

std::optional<StepResponse> analyse_step(const std::vector<TracePoint>& trace, double target_m) {
  if (trace.size() < 2) return std::nullopt;
  std::size_t start = 0;
  while (start + 1 < trace.size() &&
         std::abs(trace[start + 1].demand_m - trace.front().demand_m) <= kDemandDeparture_m)
    ++start;
  if (start + 1 == trace.size()) return std::nullopt;

  StepResponse response;
  response.start_m = trace[start].position_m;
  response.target_m = target_m;
  response.step_time_s = trace[start].time_s;
  response.final_error_m = trace.back().position_m - target_m;
  std::vector<double> t, y;
  t.reserve(trace.size());
  y.reserve(trace.size());
  for (const TracePoint& p : trace) {
    t.push_back(p.time_s);
    y.push_back(p.position_m);
  }
  response.metrics = isa::sim::step_metrics(t, y, response.step_time_s, response.start_m,
                                            target_m - response.start_m);
  return response;
}

}  // namespace isactl
