// One frequency of a stepped-sine measurement: the response Y of the measured position and
// the demand Y_d, each fitted over whole periods by least squares to
//   x(t) = a sin(w t) + b cos(w t) + c
// (the phasor a + i b; the offset c absorbs a steady-state error), and H = Y / Y_d: gain
// |H|, phase arg(H) (negative when the position lags). Fitting rather than plain correlation
// makes the result exact for sinusoids whatever the number of samples per period (a period
// is rarely a whole number of 100 us cycles). Both signals share the regressors, so one 3x3
// normal matrix serves both.
// add() and result() are RT-safe.
#pragma once

namespace isa::motion {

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

 private:
  double omega_ = 0.0;
  double offset_m_ = 0.0;
  int samples_ = 0;
  // Sums of the normal equations: regressors (sin, cos, 1) and the two signals.
  double ss_ = 0.0, sc_ = 0.0, cc_ = 0.0, s1_ = 0.0, c1_ = 0.0;
  double ds_ = 0.0, dc_ = 0.0, d1_ = 0.0;  // demand
  double ys_ = 0.0, yc_ = 0.0, y1_ = 0.0;  // measured
};

}  // namespace isa::motion
