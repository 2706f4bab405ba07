// Transport delay e^{-tau s} of the servovalve (Eq. 1) on a command that changes only at
// control-period boundaries. The delay is realised to the nearest integration sub-step, so
// every sub-step sees one constant input (no switch inside an RK4 step). RT-safe.
#pragma once

#include <array>
#include <cstdint>

namespace isa::plant {

class TransportDelay {
 public:
  static constexpr int kMaxPeriods = 64;

  // Throws std::invalid_argument if the delay exceeds kMaxPeriods - 1 control periods.
  TransportDelay(double delay_s, double control_period_s, int substeps_per_period);

  // Stores the command for the period about to be integrated (call once per period).
  void push(double command);
  // Delayed command seen by sub-step `substep` (0-based) of the current period.
  double delayed(int substep) const;
  // Resets the history to `command` (e.g. at start-up).
  void fill(double command);

 private:
  std::array<double, kMaxPeriods> history_{};
  double initial_ = 0.0;  // seen before the first pushed command has arrived
  std::int64_t period_ = -1;
  int substeps_;
  int delay_substeps_;
};

}  // namespace isa::plant
