// The study's PNGs: runs tools/sim/plot_study.py on a study folder (isa-sim study runs it
// after the study unless --no-plots). Finds the script (the given path, else the source tree,
// else beside the installed program, else the configured install prefix) and a Python with
// matplotlib ($ISA_SIM_PYTHON, else python3 on PATH, else /usr/bin/python3), and says which
// is missing when one is. Not real-time.
#pragma once

#include <string>

namespace isa::sim {

struct PlotOutcome {
  bool plotted = false;
  std::string message;  // what was run, or why nothing was
};

PlotOutcome plot_study(const std::string& study_dir, const std::string& script_path = "");

}  // namespace isa::sim
