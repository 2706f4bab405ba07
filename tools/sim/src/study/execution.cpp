#include "execution.hpp"

#include <chrono>
#include <cmath>

#include "isa/sim/parallel.hpp"

namespace isa::sim::study {
namespace {

constexpr double kArrivalBand_m = 1e-6;

bool unstable(const Scenario& sc) {
  return run_scenario(sc, false).summary.unstable;
}

std::optional<double> demand_arrival(const Scenario& sc, const std::vector<TraceRow>& trace) {
  if (sc.demand.kind != DemandKind::kStep || trace.empty()) return std::nullopt;
  const double target = sc.start_position_m + sc.demand.amplitude_m;
  std::optional<double> arrival;
  for (const TraceRow& r : trace) {
    if (std::abs(r.demand_position_m - target) > kArrivalBand_m) {
      arrival.reset();
    } else if (!arrival) {
      arrival = r.time_s - sc.demand.start_time_s;
    }
  }
  return arrival;
}

}  // namespace

Boundary find_boundary(const Context& context, const Search& search,
                       const std::vector<double>& grid, double tolerance) {
  Boundary b;
  b.tolerance = tolerance;
  const auto unstable_at = [&](double v) {
    ++b.runs;
    return unstable(search_scenario(context, search, v));
  };
  double stable_at = NAN;
  for (double v : grid) {
    if (!unstable_at(v)) {
      stable_at = v;
      continue;
    }
    if (std::isnan(stable_at)) {  // unstable already at the first (nominal) point
      b.limit = v;
      return b;
    }
    double lo = stable_at, hi = v;  // lo stable, hi unstable (either order)
    while (std::abs(hi - lo) > tolerance) {
      const double mid = 0.5 * (lo + hi);
      (unstable_at(mid) ? hi : lo) = mid;
    }
    b.limit = hi;
    b.last_stable = lo;
    return b;
  }
  b.last_stable = stable_at;
  return b;
}

Results execute(const std::vector<Job>& jobs, const std::vector<Search>& searches,
                const Context& context, int decimation) {
  const auto start = std::chrono::steady_clock::now();
  Results r;
  r.workers = default_worker_count();
  r.runs = parallel_map(jobs, [decimation](const Job& job) {
    RunResult result = run_scenario(job.scenario, job.trace);
    Run run{job, result.summary, {}, demand_arrival(job.scenario, result.trace)};
    if (job.trace) {
      for (std::size_t i = 0; i < result.trace.size(); i += static_cast<std::size_t>(decimation)) {
        run.trace.push_back(result.trace[i]);
      }
    }
    return run;
  });
  const std::vector<Boundary> found = parallel_map(searches, [&](const Search& s) {
    return find_boundary(context, s, search_grid(context, s.what),
                         search_tolerance(context, s.what));
  });
  r.total_runs = static_cast<int>(jobs.size());
  for (std::size_t i = 0; i < searches.size(); ++i) {
    r.boundaries.push_back({searches[i], found[i]});
    r.total_runs += found[i].runs;
  }
  r.simulation_wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace isa::sim::study
