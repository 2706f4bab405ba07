// The simulation study: Table 3, Fig. 6-12, the test rig (Sec. 6, Table 5, Fig. 16-22), the
// 30 mm step (Fig. 23, 25, 27), each with ideal and Table 4 sensors, and the valve-delay and
// inversion variants beyond the paper. run_study runs the experiment table
// (src/study/experiments.cpp), writes per-item CSVs and summary.json (every figure, the
// paper's values with their sources, and the verdicts computed from the figures), and renders
// report.md from summary.json. The PNGs are a separate step (plots.hpp), which the CLI runs.
// Runs on default_worker_count() threads. Not real-time.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace isa::sim {

struct StudyOptions {
  std::string out_dir;
  std::string json_path;          // empty: out_dir/summary.json only
  bool quick = false;             // the reduced version CI runs
  std::string plant_params_file;  // empty: the default parameter file
};

// Runs the study; returns 0 on success. Progress goes to stdout. Throws
// config::ConfigError for a bad parameter file, std::runtime_error for a file it cannot write.
int run_study(const StudyOptions& options);

// report.md from a summary (run_study's summary.json). Throws nlohmann::json::exception or
// std::logic_error for a summary without the figures the report needs.
std::string render_report(const nlohmann::json& summary);

// Reads `summary_path` and writes the report to `report_path`; returns 0 on success.
int render_report_file(const std::string& summary_path, const std::string& report_path);

}  // namespace isa::sim
