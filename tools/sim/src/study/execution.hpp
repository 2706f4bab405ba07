// Runs the experiment table and the boundary searches on default_worker_count() threads
// (each search sequential, the searches in parallel). Not real-time.
#pragma once

#include <optional>
#include <vector>

#include "experiments.hpp"
#include "isa/sim/runner.hpp"

namespace isa::sim::study {

struct Run {
  Job job;
  RunSummary summary;
  std::vector<TraceRow> trace;  // every `decimation`-th row, if the job keeps its trace
  // Steps: the first time after the step from which the demand stays within 1 um of the
  // target (the demand's own arrival: a generator's or a filter's).
  std::optional<double> demand_arrival_s;
};

struct Boundary {
  std::optional<double> limit;        // first unstable value found, refined by bisection
  std::optional<double> last_stable;  // the last stable value before it
  int runs = 0;
  double tolerance = 0.0;
};

struct Found {
  Search search;
  Boundary boundary;
};

struct Results {
  std::vector<Run> runs;
  std::vector<Found> boundaries;
  int total_runs = 0;
  int workers = 0;
  double simulation_wall_time_s = 0.0;
};

// Walks `grid` away from the nominal value (ordered from nominal outwards); at the first
// unstable point bisects between it and the last stable one down to `tolerance`.
Boundary find_boundary(const Context& context, const Search& search,
                       const std::vector<double>& grid, double tolerance);

Results execute(const std::vector<Job>& jobs, const std::vector<Search>& searches,
                const Context& context, int decimation);

}  // namespace isa::sim::study
