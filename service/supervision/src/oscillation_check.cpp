#include "isa/supervision/oscillation_check.hpp"

#include <algorithm>
#include <cmath>

namespace isa::supervision {

bool OscillationCheck::step(double tracking_error_m, double spool_command_m, bool loop_closed,
                            double dt_s) {
  if (!loop_closed || !std::isfinite(tracking_error_m) || !std::isfinite(spool_command_m)) {
    reset();
    return false;
  }
  // Exponential averages over kWindow_s: a rate counts each event as 1 / dt for one cycle.
  const double alpha = std::min(1.0, dt_s / kWindow_s);
  const bool at_end = std::abs(spool_command_m) >= kSpoolEndFraction * spool_range_m_;
  saturated_fraction_ += alpha * ((at_end ? 1.0 : 0.0) - saturated_fraction_);

  // The command hitting an end again and again: each entry counts (sitting at it does not).
  const bool hit = at_end && !was_at_end_;
  was_at_end_ = at_end;
  hit_rate_Hz_ += alpha * ((hit ? 1.0 / dt_s : 0.0) - hit_rate_Hz_);
  error_peak_m_ = std::max(std::abs(tracking_error_m), error_peak_m_ * (1.0 - alpha));

  const bool oscillating = saturated_fraction_ >= kMinSaturatedFraction &&
                           hit_rate_Hz_ >= kMinHitRate_Hz && error_peak_m_ >= kMinErrorPeak_m;
  return held_.update(oscillating, dt_s, kHoldTime_s);
}

void OscillationCheck::reset() {
  saturated_fraction_ = 0.0;
  hit_rate_Hz_ = 0.0;
  error_peak_m_ = 0.0;
  was_at_end_ = false;
  held_.reset();
}

}  // namespace isa::supervision
