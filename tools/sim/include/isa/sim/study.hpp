// The simulation study of issue 5: Table 3, Fig. 6-12, the test rig (Sec. 6, Table 5,
// Fig. 16-22) and the 30 mm step (Fig. 23, 25, 27), each with ideal and Table 4 sensors;
// writes per-item CSVs, the summary JSON, the PNGs (plot_study.py) and report.md into one
// folder. Sweeps run on default_worker_count() threads. Not real-time.
#pragma once

#include <string>

namespace isa::sim {

struct StudyOptions {
  std::string out_dir;
  std::string json_path;          // empty: out_dir/summary.json only
  bool quick = false;             // the reduced version CI runs
  std::string plant_params_file;  // empty: the default parameter file
  bool plots = true;              // run plot_study.py
  std::string plot_script;        // empty: found next to the sources or the install
};

// Runs the study; returns 0 on success. Progress goes to stdout.
int run_study(const StudyOptions& options);

}  // namespace isa::sim
