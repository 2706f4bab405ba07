// The study's summary (summary.json): every figure the report shows, the paper's values
// (paper.hpp) and the verdicts (verdicts.hpp), from what the run measured. The report is
// rendered from it alone. Not real-time.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "execution.hpp"

namespace isa::sim::study {

struct Provenance {
  std::string command;            // as a user would type it
  std::string plant_params_file;  // the resolved path
  std::string git_revision;       // of the build (configure time)
};

// The run of `item` with `label` at `parameter` (within 1e-6) in the summary's "results", or
// nullptr (the report and the verdicts look runs up the same way).
const nlohmann::json* find_run(const nlohmann::json& summary, const std::string& item,
                               const std::string& label, double parameter);

nlohmann::json summarize(const Context& context, const Provenance& provenance,
                         const Results& results);

}  // namespace isa::sim::study
