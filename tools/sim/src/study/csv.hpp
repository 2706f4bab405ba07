// The study's CSV files, the data behind every plot (plot_study.py reads them): traces at the
// decimated rate, step metrics per varied parameter, sweeps and the stability boundaries.
// Not real-time.
#pragma once

#include <filesystem>

#include "execution.hpp"

namespace isa::sim::study {

// Writes <item>.csv (traces), <item>_metrics.csv (items that vary a parameter), <item>.csv
// for sweeps (gain and phase), and stability_boundaries.csv into `dir`.
void write_csvs(const std::filesystem::path& dir, const std::vector<Experiment>& table,
                const Results& results, const Context& context);

}  // namespace isa::sim::study
