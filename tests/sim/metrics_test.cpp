// The study's own metric: the force-limited frequency of a sine (the signal metrics are
// tested in tests/signal).
#include "isa/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace isa::sim {
namespace {

TEST(ForceLimit, OneMillimetreAt77Kilograms) {
  // m (2 pi f)^2 A = F: 7260 N, 77 kg, 1 mm -> 48.87 Hz; at the -3 dB amplitude 58.1 Hz.
  EXPECT_NEAR(force_limited_frequency_hz(7260.0, 77.0, 1e-3), 48.87, 0.01);
  EXPECT_NEAR(force_limited_frequency_hz(7260.0, 77.0, 1e-3 / std::sqrt(2.0)), 58.12, 0.01);
}

}  // namespace
}  // namespace isa::sim
