// The paper's figures the study compares with: one table, in one place, each value with its
// source in the paper (Wilson, Plummer, Georgilas, Actuators 2025, 14, 435). The summary
// carries it (summary.json "paper"), the verdicts take their thresholds from it and the
// report's "paper" columns are rendered from it. Not real-time.
#pragma once

#include <span>
#include <string_view>

namespace isa::sim::study {

struct PaperValue {
  std::string_view id;      // key in summary.json "paper"
  double value;             // in `unit`
  std::string_view unit;    // "ms", "%", "Hz", "deg", "kg", "N", "N/m", "1" ...
  std::string_view source;  // where the paper states it
  std::string_view what;    // what it is, in the paper's words where possible
};

// Every value the study uses from the paper.
std::span<const PaperValue> paper_values();
// The value of `id`; throws std::logic_error for an id not in the table.
double paper(std::string_view id);

}  // namespace isa::sim::study
