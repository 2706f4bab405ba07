// The varying boundary layer of the sliding mode law (paper Sec. 3.3, after Slotine and Li,
// Applied Nonlinear Control, Sec. 7.2). With K_d = K(x_d), the switching gain at the desired
// state, and B = B(x_d):
//   phi' = -lambda phi + B K_d                 if K_d >= lambda phi / B
//   phi' = -lambda phi / B^2 + K_d / B         if K_d <  lambda phi / B
//   K-bar(x) = K(x) - K_d + lambda phi / B
// Both branches are linear first-order laws with the same equilibrium phi* = B K_d / lambda,
// approached from below at rate lambda and from above at rate lambda / B^2; phi never
// crosses phi* within a step of constant K_d, so each step is integrated exactly. phi is
// floored at kMinPhi (eta = 0 at rest would otherwise shrink it to zero and sat(s/phi) would
// become a sign function). RT-safe.
#pragma once

namespace isa::control {

class VaryingBoundaryLayer {
 public:
  static constexpr double kMinPhi = 1e-6;  // [m/s^2], the unit of s

  // Starts at the equilibrium for K_d.
  void reset(double k_desired, double lambda, double b) {
    phi_ = equilibrium(k_desired, lambda, b);
  }
  // Advances phi over dt with K_d, lambda and B held.
  void step(double k_desired, double lambda, double b, double dt_s);
  double phi() const { return phi_; }

  static double equilibrium(double k_desired, double lambda, double b);
  // The two-branch phi' (for tests and telemetry).
  static double rate(double phi, double k_desired, double lambda, double b);
  static double k_bar(double k_x, double k_desired, double lambda, double phi, double b) {
    return k_x - k_desired + lambda * phi / b;
  }

 private:
  double phi_ = kMinPhi;
};

}  // namespace isa::control
