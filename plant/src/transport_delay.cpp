#include "isa/plant/transport_delay.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace isa::plant {

TransportDelay::TransportDelay(double delay_s, double control_period_s, int substeps_per_period)
    : substeps_(substeps_per_period),
      delay_substeps_(
          static_cast<int>(std::lround(delay_s / control_period_s * substeps_per_period))) {
  if (delay_substeps_ >= (kMaxPeriods - 1) * substeps_) {
    throw std::invalid_argument("valve.delay_s = " + std::to_string(delay_s) + " exceeds " +
                                std::to_string(kMaxPeriods - 1) + " control periods");
  }
}

void TransportDelay::fill(double command) {
  history_.fill(command);
  initial_ = command;
}

void TransportDelay::push(double command) {
  ++period_;
  history_[static_cast<std::size_t>(period_ % kMaxPeriods)] = command;
}

double TransportDelay::delayed(int substep) const {
  // Absolute sub-step index n of this step, minus the delay, floor-divided into periods.
  const std::int64_t n = period_ * substeps_ + substep - delay_substeps_;
  const std::int64_t period = n >= 0 ? n / substeps_ : -1;
  if (period < 0) return initial_;
  return history_[static_cast<std::size_t>(period % kMaxPeriods)];
}

}  // namespace isa::plant
