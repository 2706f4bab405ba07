// Motion command validation: every field class, each rejection naming the field, the value
// and the allowed range, within the IDL's string<128>.
#include "isa/motion/motion_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace isa::motion {
namespace {

const MotionBounds kBounds{};  // soft limits [0.005, 0.095], 0.45 m/s, (0, 200] Hz

MotionSpec move_to(double target) {
  MotionSpec s;
  s.kind = MotionKind::kMoveTo;
  s.target_position_m = target;
  return s;
}

MotionSpec sine() {
  MotionSpec s;
  s.kind = MotionKind::kSine;
  s.centre_position_m = 0.05;
  s.amplitude_m = 0.001;
  s.frequency_Hz = 10.0;
  s.duration_s = 2.0;
  return s;
}

MotionSpec sweep() {
  MotionSpec s;
  s.kind = MotionKind::kSweep;
  s.centre_position_m = 0.05;
  s.amplitude_m = 0.001;
  s.start_frequency_Hz = 5.0;
  s.stop_frequency_Hz = 60.0;
  s.frequency_count = 12;
  s.settle_cycles = 5;
  s.measure_cycles = 5;
  return s;
}

// The rejection text ("" when valid), checked to fit string<128>.
std::string reason(const MotionSpec& spec) {
  const auto r = validate(spec, kBounds);
  if (!r) return "";
  EXPECT_LE(r->size(), kMaxReasonLength) << *r;
  return *r;
}

TEST(MotionSpecValidation, ValidSpecsOfEveryKindPass) {
  EXPECT_EQ(reason(move_to(0.08)), "");
  MotionSpec step = move_to(0.005);
  step.kind = MotionKind::kStep;
  EXPECT_EQ(reason(step), "");
  EXPECT_EQ(reason(sine()), "");
  EXPECT_EQ(reason(sweep()), "");
  MotionSpec stop;
  stop.kind = MotionKind::kStop;
  stop.start_time_ns = 123456789;
  EXPECT_EQ(reason(stop), "");
  MotionSpec limited = move_to(0.02);
  limited.max_velocity_m_s = 0.45;
  limited.max_acceleration_m_s2 = 10.0;
  limited.max_jerk_m_s3 = 2000.0;
  EXPECT_EQ(reason(limited), "");
}

TEST(MotionSpecValidation, PositionsOutsideTheSoftLimitsOrNotFinite) {
  EXPECT_EQ(reason(move_to(0.2)), "target_position_m = 0.2 is outside [0.005, 0.095]");
  EXPECT_EQ(reason(move_to(0.0049)), "target_position_m = 0.0049 is outside [0.005, 0.095]");
  EXPECT_EQ(reason(move_to(std::nan(""))), "target_position_m = nan is outside [0.005, 0.095]");
  MotionSpec step = move_to(-std::numeric_limits<double>::infinity());
  step.kind = MotionKind::kStep;
  EXPECT_EQ(reason(step), "target_position_m = -inf is outside [0.005, 0.095]");
}

TEST(MotionSpecValidation, PerMoveLimitsZeroOrUpToTheCaps) {
  MotionSpec s = move_to(0.05);
  s.max_velocity_m_s = 0.5;
  EXPECT_EQ(reason(s), "max_velocity_m_s = 0.5 is outside [0, 0.45]");
  s.max_velocity_m_s = -0.1;
  EXPECT_EQ(reason(s), "max_velocity_m_s = -0.1 is outside [0, 0.45]");
  s.max_velocity_m_s = 0.0;
  s.max_acceleration_m_s2 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(reason(s), "max_acceleration_m_s2 = inf is outside [0, 200]");
  s.max_acceleration_m_s2 = 0.0;
  s.max_jerk_m_s3 = 1e5;
  EXPECT_EQ(reason(s), "max_jerk_m_s3 = 100000 is outside [0, 2000]");
  MotionSpec stop;
  stop.kind = MotionKind::kStop;
  stop.max_acceleration_m_s2 = std::nan("");
  EXPECT_EQ(reason(stop), "max_acceleration_m_s2 = nan is outside [0, 200]");
}

TEST(MotionSpecValidation, SineFrequencyDurationAndExcursion) {
  MotionSpec s = sine();
  s.frequency_Hz = 0.0;
  EXPECT_EQ(reason(s), "frequency_Hz = 0 is outside (0, 200]");
  s.frequency_Hz = 250.0;
  EXPECT_EQ(reason(s), "frequency_Hz = 250 is outside (0, 200]");
  s = sine();
  s.duration_s = -1.0;
  EXPECT_EQ(reason(s), "duration_s = -1 is outside [0, 3600]");
  s = sine();
  s.centre_position_m = 0.004;
  EXPECT_EQ(reason(s), "centre_position_m = 0.004 is outside [0.005, 0.095]");
  // centre +/- amplitude must stay inside the soft limits: 10 mm from the lower one.
  s = sine();
  s.frequency_Hz = 1.0;
  s.centre_position_m = 0.015;
  s.amplitude_m = 0.011;
  EXPECT_EQ(reason(s), "amplitude_m = 0.011 is outside (0, 0.01]");
  s.amplitude_m = 0.0;
  EXPECT_EQ(reason(s), "amplitude_m = 0 is outside (0, 0.01]");
  // Peak velocity 2 pi f A within 0.45 m/s: 2 mm at 50 Hz would be 0.63 m/s.
  s = sine();
  s.frequency_Hz = 50.0;
  s.amplitude_m = 0.002;
  EXPECT_EQ(reason(s), "amplitude_m = 0.002 is outside (0, 0.00143239]");
}

TEST(MotionSpecValidation, SweepFrequenciesCountsAndLength) {
  MotionSpec s = sweep();
  s.start_frequency_Hz = -1.0;
  EXPECT_EQ(reason(s), "start_frequency_Hz = -1 is outside (0, 200]");
  s = sweep();
  s.stop_frequency_Hz = 5.0;
  EXPECT_EQ(reason(s), "stop_frequency_Hz = 5 is outside (5, 200]");
  s = sweep();
  s.frequency_count = 1;
  EXPECT_EQ(reason(s), "frequency_count = 1 is outside [2, 256]");
  s.frequency_count = 257;
  EXPECT_EQ(reason(s), "frequency_count = 257 is outside [2, 256]");
  s = sweep();
  s.measure_cycles = 0;
  EXPECT_EQ(reason(s), "measure_cycles = 0 is outside [1, 1000]");
  s = sweep();
  s.settle_cycles = 1001;
  EXPECT_EQ(reason(s), "settle_cycles = 1001 is outside [0, 1000]");
  // 256 frequencies from 0.01 Hz with 1000 + 1000 cycles: far beyond an hour.
  s = sweep();
  s.start_frequency_Hz = 0.01;
  s.frequency_count = 256;
  s.settle_cycles = 1000;
  s.measure_cycles = 1000;
  EXPECT_NE(reason(s).find("sweep length_s = "), std::string::npos) << reason(s);
  EXPECT_NE(reason(s).find("is outside [0, 3600]"), std::string::npos) << reason(s);
  // The peak velocity is checked at the highest frequency.
  s = sweep();
  s.stop_frequency_Hz = 100.0;
  EXPECT_EQ(reason(s), "amplitude_m = 0.001 is outside (0, 0.000716197]");
}

TEST(MotionSpecValidation, KindAndStartTime) {
  MotionSpec s = move_to(0.05);
  s.kind = static_cast<MotionKind>(9);
  EXPECT_EQ(reason(s), "kind = 9 is outside [0, 4]");
  s = move_to(0.05);
  s.start_time_ns = -5;
  EXPECT_EQ(reason(s), "start_time_ns = -5 is outside [0, inf)");
}

TEST(MotionSpecValidation, SweepFrequenciesAreLogSpacedEndToEnd) {
  const MotionSpec s = sweep();
  EXPECT_DOUBLE_EQ(sweep_frequency_Hz(s, 0), 5.0);
  EXPECT_NEAR(sweep_frequency_Hz(s, 11), 60.0, 1e-12);
  const double ratio = sweep_frequency_Hz(s, 1) / sweep_frequency_Hz(s, 0);
  for (std::uint32_t k = 1; k < 12; ++k) {
    EXPECT_NEAR(sweep_frequency_Hz(s, k) / sweep_frequency_Hz(s, k - 1), ratio, 1e-12);
  }
}

}  // namespace
}  // namespace isa::motion
