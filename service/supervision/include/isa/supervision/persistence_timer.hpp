// How long a condition has held without a break, so that one noisy sample does not trip a
// check. RT-safe (no allocation, no exceptions).
#pragma once

namespace isa::supervision {

class PersistenceTimer {
 public:
  // One cycle of `dt_s`: true once the condition has held in consecutive cycles whose periods
  // add up to `required_s` (0: at once); false, and the time back to zero, when it does not.
  bool update(bool condition, double dt_s, double required_s) {
    held_s_ = condition ? held_s_ + dt_s : 0.0;
    return condition && held_s_ >= required_s - kTolerance_s;
  }
  double held_s() const { return held_s_; }
  void reset() { held_s_ = 0.0; }

 private:
  // A sum of 1e-4 s periods is not exact in binary: 500 of them may fall short of 0.05 s by
  // an ulp. Far below one period, so a check still trips in the cycle its time is reached.
  static constexpr double kTolerance_s = 1e-9;

  double held_s_ = 0.0;
};

}  // namespace isa::supervision
