// Varying boundary layer (paper Sec. 3.3; Slotine and Li Sec. 7.2).
#include "isa/control/boundary_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace isa::control {
namespace {

TEST(BoundaryLayer, FollowsTheTwoBranchDynamicsForAKnownDesiredGain) {
  const double lambda = 2.0 * M_PI * 45.0;
  const double b = 1.48;
  const double dt = 1e-4;
  VaryingBoundaryLayer layer;
  layer.reset(740.0, lambda, b);
  // Independent reference: RK4 on the two-branch law with 100 sub-steps per period.
  double phi = layer.phi();
  const auto k_desired = [](double t) {  // rising, then falling steeply: both branches
    return t < 0.05 ? 740.0 + 2e5 * t : std::max(740.0, 10740.0 - 4e5 * (t - 0.05));
  };
  double worst = 0.0;
  bool saw_rising = false, saw_falling = false;
  for (int i = 0; i < 1000; ++i) {
    const double t = i * dt;
    const double k = k_desired(t);
    const double h = dt / 100.0;
    for (int j = 0; j < 100; ++j) {
      const auto f = [&](double p) { return VaryingBoundaryLayer::rate(p, k, lambda, b); };
      const double k1 = f(phi), k2 = f(phi + 0.5 * h * k1), k3 = f(phi + 0.5 * h * k2),
                   k4 = f(phi + h * k3);
      phi += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const double rate = VaryingBoundaryLayer::rate(layer.phi(), k, lambda, b);
    saw_rising = saw_rising || rate > 0.0;
    saw_falling = saw_falling || rate < 0.0;
    layer.step(k, lambda, b, dt);
    worst = std::max(worst, std::abs(layer.phi() - phi) / phi);
  }
  EXPECT_TRUE(saw_rising && saw_falling);
  EXPECT_LT(worst, 1e-6);
}

TEST(BoundaryLayer, BranchesMatchTheirFormulas) {
  const double lambda = 300.0, b = 1.5, k = 600.0;
  // Below the equilibrium B K / lambda = 3: phi' = -lambda phi + B K.
  EXPECT_DOUBLE_EQ(VaryingBoundaryLayer::rate(2.0, k, lambda, b), -lambda * 2.0 + b * k);
  // Above: phi' = -lambda phi / B^2 + K / B.
  EXPECT_DOUBLE_EQ(VaryingBoundaryLayer::rate(4.0, k, lambda, b), -lambda * 4.0 / (b * b) + k / b);
  EXPECT_DOUBLE_EQ(VaryingBoundaryLayer::equilibrium(k, lambda, b), 3.0);
  // K-bar = K(x) - K(x_d) + lambda phi / B.
  EXPECT_DOUBLE_EQ(VaryingBoundaryLayer::k_bar(900.0, k, lambda, 4.0, b),
                   900.0 - 600.0 + 300.0 * 4.0 / 1.5);
}

TEST(BoundaryLayer, NeverCollapsesBelowItsFloor) {
  VaryingBoundaryLayer layer;
  layer.reset(0.0, 300.0, 1.48);
  for (int i = 0; i < 1000; ++i) layer.step(0.0, 300.0, 1.48, 1e-4);
  EXPECT_GE(layer.phi(), VaryingBoundaryLayer::kMinPhi);
}

}  // namespace
}  // namespace isa::control
