// The faded sine: its derivatives are those of its position (central differences), it starts
// and ends at rest on the centre, and it is the plain sine between the fades.
#include "isa/motion/sine_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace isa::motion {
namespace {

const SineSegment kSegment{0.05, 0.002, 7.0, 2.0 / 7.0, 3.0 / 7.0, 1.5};

TEST(SineProfile, DerivativesMatchCentralDifferences) {
  const double h = 1e-6;
  double worst[3] = {0, 0, 0};
  for (double t = 2 * h; t < kSegment.length_s - 2 * h; t += 1.7e-3) {
    const control::Demand d = sine_demand(kSegment, t);
    const control::Demand before = sine_demand(kSegment, t - h);
    const control::Demand after = sine_demand(kSegment, t + h);
    // Scaled by the derivative's size (A w^k) so the three compare alike.
    const double w = 2 * M_PI * kSegment.frequency_Hz;
    const double a = kSegment.amplitude_m;
    worst[0] = std::max(
        worst[0],
        std::abs((after.position_m - before.position_m) / (2 * h) - d.velocity_m_s) / (a * w));
    worst[1] = std::max(worst[1], std::abs((after.velocity_m_s - before.velocity_m_s) / (2 * h) -
                                           d.acceleration_m_s2) /
                                      (a * w * w));
    worst[2] = std::max(
        worst[2],
        std::abs((after.acceleration_m_s2 - before.acceleration_m_s2) / (2 * h) - d.jerk_m_s3) /
            (a * w * w * w));
  }
  EXPECT_LT(worst[0], 1e-6);
  EXPECT_LT(worst[1], 1e-6);
  EXPECT_LT(worst[2], 1e-6);
}

TEST(SineProfile, StartsAndEndsAtRestOnTheCentreAndIsPlainInBetween) {
  for (const double t : {0.0, kSegment.length_s}) {
    const control::Demand d = sine_demand(kSegment, t);
    EXPECT_NEAR(d.position_m, kSegment.centre_m, 1e-15);
    EXPECT_NEAR(d.velocity_m_s, 0.0, 1e-15);
    EXPECT_NEAR(d.acceleration_m_s2, 0.0, 1e-12);
    EXPECT_NEAR(d.jerk_m_s3, 0.0, 1e-9);
  }
  const double w = 2 * M_PI * kSegment.frequency_Hz;
  for (double t = kSegment.fade_in_s; t <= kSegment.length_s - kSegment.fade_out_s; t += 1e-3) {
    const control::Demand d = sine_demand(kSegment, t);
    EXPECT_NEAR(d.position_m, 0.05 + 0.002 * std::sin(w * t), 1e-15);
    EXPECT_NEAR(d.velocity_m_s, 0.002 * w * std::cos(w * t), 1e-12);
  }
  // The envelope's ends at whole periods meet the plain sine with the same jerk.
  const double t = kSegment.fade_in_s;
  EXPECT_NEAR(sine_demand(kSegment, t - 1e-9).jerk_m_s3, sine_demand(kSegment, t + 1e-9).jerk_m_s3,
              1e-3);
}

TEST(SineProfile, WholePeriodsCoverTheMinimum) {
  EXPECT_DOUBLE_EQ(whole_periods_s(10.0, 0.1), 0.1);
  EXPECT_DOUBLE_EQ(whole_periods_s(7.0, 0.1), 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(whole_periods_s(45.0, 0.1), 5.0 / 45.0);
  EXPECT_DOUBLE_EQ(whole_periods_s(2.0, 0.0), 0.5);
}

}  // namespace
}  // namespace isa::motion
