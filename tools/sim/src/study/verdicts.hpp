// The verdicts on the paper's claims, computed from the summary's own figures (so a run with
// another parameter file gets the verdicts of that run). Each verdict is a list of conditions
// {quantity, value, op, threshold[, tolerance]} with whether each holds; the verdict is
// "reproduced" if all hold, "partly" if some do, "not reproduced" if none does.
// tests/sim/check_study.py recomputes every condition from its value and threshold.
// Not real-time.
#pragma once

#include <nlohmann/json.hpp>

namespace isa::sim::study {

// A figure compared with the paper's: within this fraction of it.
inline constexpr double kNearTolerance = 0.2;

// `summary`: summarize()'s object without "verdicts".
nlohmann::json verdicts(const nlohmann::json& summary);

}  // namespace isa::sim::study
