// One frequency of a stepped-sine measurement: the response Y of the measured position and
// the demand Y_d, each fitted over whole periods by least squares to
//   x(t) = a sin(w t) + b cos(w t) + c + d (t - t_0)
// (the phasor a + i b; the offset c absorbs a steady-state error, the drift d a slow
// movement of the mean; t_0 is the first sample's time), and H = Y / Y_d: gain |H|, phase
// arg(H) (negative when the position lags). Fitting rather than plain correlation makes the
// result exact for sinusoids whatever the number of samples per period (a period is rarely a
// whole number of 100 us cycles). Both signals share the regressors, so one normal matrix
// serves both.
//
// Why the drift term: in the study's stepped sines the piston's mean moves during a
// measurement window (it settles after each frequency change, and near saturation the
// response is not symmetric); a linear trend over whole periods is not orthogonal to sin and
// cos, so without the term it leaks into the phasor. Measured on the full study (390 sweep
// points; `isa-sim study`, tools/sim/README.md "The sine fitter"): without the drift term
// the gains moved by up to 5.5 dB and the phases by up to 34 deg against the former batch
// fitter with the term (0.49 dB and 2.5 deg at or below 60 Hz), the -3 dB bandwidth by up to
// 0.35 Hz (SMC, ideal sensors: 55.95 -> 56.30 Hz) and the -90 deg frequency by up to 1.9 Hz;
// with it the results agree with that fitter to 1e-12. So the term stays.
//
// Streaming: add() one sample at a time, fixed storage, no allocation, so the
// service's SWEEP (isa::motion) fits in its RT loop; the study (isa-sim) and the tests use
// the same fitter on their logged windows.
// add() and result() are RT-safe.
#pragma once

#include <array>

namespace isa::signal {

class FrequencyResponseFit {
 public:
  struct Result {
    double gain = 0.0;
    double phase_rad = 0.0;  // in (-pi, pi]
    bool valid = false;      // enough samples and a demand to compare with
  };

  // Start afresh at angular frequency `omega_rad_s`; `offset_m` is subtracted from both
  // signals (e.g. the sine's centre) to keep the sums well scaled.
  void reset(double omega_rad_s, double offset_m);
  // One sample at `t_s` (the sine's own time, whose phase is w t).
  void add(double t_s, double demand_m, double measured_m);
  Result result() const;
  int samples() const { return samples_; }

  // Regressors: sin, cos, 1, t - t_0.
  static constexpr int kRegressors = 4;

 private:
  double omega_ = 0.0;
  double offset_m_ = 0.0;
  double t0_s_ = 0.0;
  int samples_ = 0;
  // Sums of the normal equations: the regressors' products (upper triangle used), and each
  // signal against each regressor.
  std::array<std::array<double, kRegressors>, kRegressors> normal_{};
  std::array<double, kRegressors> demand_{}, measured_{};
};

}  // namespace isa::signal
