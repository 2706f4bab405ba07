// Table 4 sensor model: quantisation, clipping with saturation bits, the 1 kHz encoder held
// between samples, ideal mode, and seeded noise.
#include "isa/plant/sensor_model.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "isa/plant/parameters.hpp"
#include "isa/plant/sensor_frame.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::plant {
namespace {

constexpr double kStroke = 0.100;
constexpr double kPeriod = 100e-6;

SensorParams default_sensors() {
  return default_plant_params().sensors;
}

// Values well inside every range.
SensedQuantities inside() {
  return SensedQuantities{0.05, 0.1e-3, 1000.0, 150e5, 1e5, 80e5, 60e5, 5e-3};
}

double step_of(const AnalogChannelParams& c) {
  return (c.max - c.min) / (std::ldexp(1.0, c.bits) - 1.0);
}

// One analogue channel: its parameters, its input and its output.
struct Channel {
  const char* name;
  AnalogChannelParams SensorParams::*params;
  double SensedQuantities::*input;
  double SensorFrame::*output;
  std::uint32_t bit;
};

const Channel kChannels[] = {
    {"spool", &SensorParams::spool, &SensedQuantities::spool_position_m,
     &SensorFrame::spool_position_m, kSaturatedSpool},
    {"force", &SensorParams::force, &SensedQuantities::rod_force_N, &SensorFrame::force_N,
     kSaturatedForce},
    {"supply", &SensorParams::pressure, &SensedQuantities::supply_pressure_Pa,
     &SensorFrame::supply_pressure_Pa, kSaturatedSupplyPressure},
    {"return", &SensorParams::pressure, &SensedQuantities::return_pressure_Pa,
     &SensorFrame::return_pressure_Pa, kSaturatedReturnPressure},
    {"P1", &SensorParams::pressure, &SensedQuantities::chamber_pressure_1_Pa,
     &SensorFrame::chamber_pressure_1_Pa, kSaturatedChamberPressure1},
    {"P2", &SensorParams::pressure, &SensedQuantities::chamber_pressure_2_Pa,
     &SensorFrame::chamber_pressure_2_Pa, kSaturatedChamberPressure2},
    {"motor current", &SensorParams::motor_current, &SensedQuantities::motor_current_A,
     &SensorFrame::motor_current_A, kSaturatedMotorCurrent},
};

// Samples `q` once at `period` with a fresh frame.
SensorFrame sample_once(SensorModel& model, const SensedQuantities& q, std::uint64_t period = 0) {
  SensorFrame frame;
  model.sample(q, period, static_cast<double>(period) * kPeriod, frame);
  return frame;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_frame(const SensorFrame& a, const SensorFrame& b) {
  return same_bits(a.time_s, b.time_s) && same_bits(a.piston_position_m, b.piston_position_m) &&
         a.position_sample_count == b.position_sample_count &&
         same_bits(a.spool_position_m, b.spool_position_m) && same_bits(a.force_N, b.force_N) &&
         same_bits(a.supply_pressure_Pa, b.supply_pressure_Pa) &&
         same_bits(a.return_pressure_Pa, b.return_pressure_Pa) &&
         same_bits(a.chamber_pressure_1_Pa, b.chamber_pressure_1_Pa) &&
         same_bits(a.chamber_pressure_2_Pa, b.chamber_pressure_2_Pa) &&
         same_bits(a.motor_current_A, b.motor_current_A) && a.saturated == b.saturated;
}

// ---------------------------------------------------------------------------------------------
// Quantisation

TEST(SensorModelQuantisation, PressureIs12BitsOverZeroTo200Bar) {
  const SensorParams params = default_sensors();
  ASSERT_EQ(params.pressure.min, 0.0);
  ASSERT_EQ(params.pressure.max, 200e5);
  ASSERT_EQ(params.pressure.bits, 12);
  const double step = 200e5 / 4095.0;
  EXPECT_DOUBLE_EQ(step_of(params.pressure), step);

  SensorModel model(params, kStroke, kPeriod);
  std::set<double> distinct;
  constexpr int kSamples = 20011;
  for (int i = 0; i <= kSamples; ++i) {
    const double p = 200e5 * i / kSamples;
    SensedQuantities q = inside();
    q.supply_pressure_Pa = q.return_pressure_Pa = q.chamber_pressure_1_Pa =
        q.chamber_pressure_2_Pa = p;
    const SensorFrame f = sample_once(model, q);
    for (const double out : {f.supply_pressure_Pa, f.return_pressure_Pa, f.chamber_pressure_1_Pa,
                             f.chamber_pressure_2_Pa}) {
      const double code = out / step;
      ASSERT_NEAR(code, std::round(code), 1e-6) << "input " << p << " read " << out;
      ASSERT_LE(std::abs(out - p), 0.5 * step * (1.0 + 1e-9)) << "input " << p;
    }
    EXPECT_EQ(f.supply_pressure_Pa, f.chamber_pressure_2_Pa);
    distinct.insert(f.chamber_pressure_1_Pa);
  }
  EXPECT_EQ(distinct.size(), 4096u);  // every 12-bit code, no more
}

TEST(SensorModelQuantisation, RoundsToTheNearestCode) {
  const SensorParams params = default_sensors();
  SensorModel model(params, kStroke, kPeriod);
  const double step = 200e5 / 4095.0;
  for (const int k : {1, 17, 2048, 4000}) {
    SensedQuantities q = inside();
    q.chamber_pressure_1_Pa = (k + 0.49) * step;
    q.chamber_pressure_2_Pa = (k + 0.51) * step;
    const SensorFrame f = sample_once(model, q);
    EXPECT_DOUBLE_EQ(f.chamber_pressure_1_Pa, k * step);
    EXPECT_DOUBLE_EQ(f.chamber_pressure_2_Pa, (k + 1) * step);
  }
}

TEST(SensorModelQuantisation, EveryAnalogueChannelIsAMultipleOfItsStepFromMin) {
  const SensorParams params = default_sensors();
  for (const Channel& ch : kChannels) {
    SCOPED_TRACE(ch.name);
    const AnalogChannelParams& c = params.*ch.params;
    const double step = step_of(c);
    SensorModel model(params, kStroke, kPeriod);
    constexpr int kSamples = 5003;
    for (int i = 0; i <= kSamples; ++i) {
      const double value = c.min + (c.max - c.min) * i / kSamples;
      SensedQuantities q = inside();
      q.*ch.input = value;
      const double out = sample_once(model, q).*ch.output;
      const double code = (out - c.min) / step;
      ASSERT_NEAR(code, std::round(code), 1e-6) << "input " << value;
      ASSERT_GE(code, -1e-9);
      ASSERT_LE(code, 4095.0 + 1e-9);
      ASSERT_LE(std::abs(out - value), 0.5 * step * (1.0 + 1e-9)) << "input " << value;
    }
  }
}

TEST(SensorModelQuantisation, EncoderResolutionIsOneMicrometre) {
  const SensorParams params = default_sensors();
  ASSERT_EQ(params.position_resolution_m, 1e-6);
  SensorModel model(params, kStroke, kPeriod);
  std::set<double> distinct;
  constexpr int kSamples = 49999;
  for (int i = 0; i <= kSamples; ++i) {
    const double y = kStroke * i / kSamples;
    SensedQuantities q = inside();
    q.piston_position_m = y;
    const SensorFrame f = sample_once(model, q, 10u * static_cast<std::uint64_t>(i));
    ASSERT_EQ(f.position_sample_count, 1u);  // a fresh frame, sampled at an encoder period
    const double counts = f.piston_position_m / 1e-6;
    ASSERT_NEAR(counts, std::round(counts), 1e-6) << "input " << y;
    ASSERT_LE(std::abs(f.piston_position_m - y), 0.5e-6 * (1.0 + 1e-9)) << "input " << y;
    distinct.insert(f.piston_position_m);
  }
  EXPECT_EQ(distinct.size(), static_cast<std::size_t>(kSamples + 1));  // ~2 um apart: no merging
}

// ---------------------------------------------------------------------------------------------
// Range ends: clipped, never wrapped, flagged

TEST(SensorModelSaturation, PressureClipsAtBothEndsWithItsBit) {
  SensorModel model(default_sensors(), kStroke, kPeriod);
  SensedQuantities q = inside();
  q.supply_pressure_Pa = 250e5;
  q.chamber_pressure_1_Pa = 1e12;  // far beyond: no wrap of the code
  q.chamber_pressure_2_Pa = -3e5;
  q.return_pressure_Pa = -1e12;
  const SensorFrame f = sample_once(model, q);
  EXPECT_EQ(f.supply_pressure_Pa, 200e5);
  EXPECT_EQ(f.chamber_pressure_1_Pa, 200e5);
  EXPECT_EQ(f.chamber_pressure_2_Pa, 0.0);
  EXPECT_EQ(f.return_pressure_Pa, 0.0);
  EXPECT_EQ(f.saturated, kSaturatedSupplyPressure | kSaturatedChamberPressure1 |
                             kSaturatedChamberPressure2 | kSaturatedReturnPressure);
}

TEST(SensorModelSaturation, ForceSpoolAndCurrentClipWithTheirBits) {
  SensorModel model(default_sensors(), kStroke, kPeriod);
  {
    SensedQuantities q = inside();
    q.rod_force_N = 9000.0;
    const SensorFrame f = sample_once(model, q);
    EXPECT_EQ(f.force_N, 7260.0);
    EXPECT_EQ(f.saturated, kSaturatedForce);
  }
  {
    SensedQuantities q = inside();
    q.rod_force_N = -1e9;
    q.spool_position_m = 2e-3;
    q.motor_current_A = -1.0;
    const SensorFrame f = sample_once(model, q);
    EXPECT_EQ(f.force_N, -5000.0);
    EXPECT_EQ(f.spool_position_m, 0.6e-3);
    EXPECT_EQ(f.motor_current_A, -20e-3);
    EXPECT_EQ(f.saturated, kSaturatedForce | kSaturatedSpool | kSaturatedMotorCurrent);
  }
}

TEST(SensorModelSaturation, PositionClipsToTheStrokeWithItsBit) {
  SensorModel model(default_sensors(), kStroke, kPeriod);
  {
    SensedQuantities q = inside();
    q.piston_position_m = 0.15;
    const SensorFrame f = sample_once(model, q);
    // 100000 counts x 1e-6 m; the product is one ulp below 0.1 in binary.
    EXPECT_DOUBLE_EQ(f.piston_position_m, kStroke);
    EXPECT_EQ(f.saturated, kSaturatedPosition);
  }
  {
    SensedQuantities q = inside();
    q.piston_position_m = -0.01;
    const SensorFrame f = sample_once(model, q);
    EXPECT_EQ(f.piston_position_m, 0.0);
    EXPECT_EQ(f.saturated, kSaturatedPosition);
  }
}

TEST(SensorModelSaturation, NoBitsInsideTheRanges) {
  SensorModel model(default_sensors(), kStroke, kPeriod);
  SensorFrame frame;
  for (std::uint64_t k = 0; k < 50; ++k) {
    SensedQuantities q = inside();
    q.piston_position_m = 0.001 + 0.001 * static_cast<double>(k);
    q.chamber_pressure_1_Pa = 1e5 + 3e5 * static_cast<double>(k);
    q.rod_force_N = -4900.0 + 240.0 * static_cast<double>(k);
    model.sample(q, k, static_cast<double>(k) * kPeriod, frame);
    EXPECT_EQ(frame.saturated, 0u) << "period " << k;
  }
}

TEST(SensorModelSaturation, PositionBitIsHeldWithThePositionReading) {
  SensorModel model(default_sensors(), kStroke, kPeriod);
  SensorFrame frame;
  SensedQuantities q = inside();
  q.piston_position_m = 0.2;
  q.supply_pressure_Pa = 300e5;
  model.sample(q, 0, 0.0, frame);
  EXPECT_EQ(frame.saturated, kSaturatedPosition | kSaturatedSupplyPressure);
  q = inside();  // back inside: pressure bit clears at once, position waits for its sample
  for (std::uint64_t k = 1; k < 10; ++k) {
    model.sample(q, k, static_cast<double>(k) * kPeriod, frame);
    EXPECT_EQ(frame.saturated, kSaturatedPosition) << "period " << k;
    EXPECT_DOUBLE_EQ(frame.piston_position_m, kStroke);
  }
  model.sample(q, 10, 10 * kPeriod, frame);
  EXPECT_EQ(frame.saturated, 0u);
  EXPECT_DOUBLE_EQ(frame.piston_position_m, 0.05);
}

// The header (sensor_frame.hpp) says a bit is set "when the reading sits at an end of its
// range"; sensor_model.cpp decides from the unquantised value instead, so an input within half
// a step of an end reads exactly full scale (or min) with the bit clear.
TEST(SensorModelSaturation, BitSetExactlyWhenReadingAtRangeEnd) {
  SensorModel model(default_sensors(), kStroke, kPeriod);
  const double step = 200e5 / 4095.0;
  SensedQuantities q = inside();
  q.supply_pressure_Pa = 200e5 - 0.4 * step;
  q.return_pressure_Pa = 0.4 * step;
  const SensorFrame f = sample_once(model, q);
  ASSERT_EQ(f.supply_pressure_Pa, 200e5);
  ASSERT_EQ(f.return_pressure_Pa, 0.0);
  EXPECT_EQ(f.saturated, kSaturatedSupplyPressure | kSaturatedReturnPressure);
}

// ---------------------------------------------------------------------------------------------
// Sample rates

TEST(SensorModelRates, PositionUpdatesAt1kHzAndHoldsWhilePressuresUpdateEveryPeriod) {
  SensorModel model(default_sensors(), kStroke, kPeriod);
  SensorFrame frame;
  SensorFrame previous;
  double held_position = -1.0;
  for (std::uint64_t k = 0; k < 100; ++k) {
    const double kd = static_cast<double>(k);
    SensedQuantities q = inside();
    q.piston_position_m = 0.01 + 10e-6 * kd;    // 10 counts per period
    q.chamber_pressure_1_Pa = 50e5 + 2e4 * kd;  // ~4 codes per period
    q.chamber_pressure_2_Pa = 150e5 - 2e4 * kd;
    q.supply_pressure_Pa = 100e5 + 2e4 * kd;
    q.return_pressure_Pa = 1e5 + 2e4 * kd;
    model.sample(q, k, kd * kPeriod, frame);
    SCOPED_TRACE("period " + std::to_string(k));

    EXPECT_EQ(frame.position_sample_count, k / 10 + 1);
    if (k % 10 == 0) {
      EXPECT_NEAR(frame.piston_position_m, q.piston_position_m, 0.5e-6);
      if (k > 0) {
        EXPECT_NE(frame.piston_position_m, held_position);
      }
      held_position = frame.piston_position_m;
    } else {
      EXPECT_EQ(frame.piston_position_m, held_position);  // held, not re-sampled
    }
    EXPECT_EQ(frame.time_s, kd * kPeriod);
    const double step = 200e5 / 4095.0;
    EXPECT_NEAR(frame.chamber_pressure_1_Pa, q.chamber_pressure_1_Pa, 0.5 * step);
    EXPECT_NEAR(frame.chamber_pressure_2_Pa, q.chamber_pressure_2_Pa, 0.5 * step);
    EXPECT_NEAR(frame.supply_pressure_Pa, q.supply_pressure_Pa, 0.5 * step);
    EXPECT_NEAR(frame.return_pressure_Pa, q.return_pressure_Pa, 0.5 * step);
    if (k > 0) {
      EXPECT_NE(frame.chamber_pressure_1_Pa, previous.chamber_pressure_1_Pa);
      EXPECT_NE(frame.chamber_pressure_2_Pa, previous.chamber_pressure_2_Pa);
      EXPECT_NE(frame.supply_pressure_Pa, previous.supply_pressure_Pa);
      EXPECT_NE(frame.return_pressure_Pa, previous.return_pressure_Pa);
    }
    previous = frame;
  }
}

TEST(SensorModelRates, DecimationFollowsTheConfiguredEncoderRate) {
  SensorParams params = default_sensors();
  params.position_rate_hz = 2000.0;  // every 5th period at 10 kHz
  SensorModel model(params, kStroke, kPeriod);
  SensorFrame frame;
  for (std::uint64_t k = 0; k < 23; ++k) {
    SensedQuantities q = inside();
    q.piston_position_m = 0.02 + 5e-6 * static_cast<double>(k);
    model.sample(q, k, 0.0, frame);
    EXPECT_EQ(frame.position_sample_count, k / 5 + 1) << "period " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Ideal sensors

TEST(SensorModelIdeal, EveryChannelExactEveryPeriodWithoutClipping) {
  SensorParams params = default_sensors();
  params.ideal = true;
  params.noise_enabled = true;  // ideal overrides noise
  params.position_noise_std_m = 1e-6;
  SensorModel model(params, kStroke, kPeriod);
  SensorFrame frame;
  for (std::uint64_t k = 0; k < 30; ++k) {
    const double kd = static_cast<double>(k);
    // Irrational-ish values, several beyond their ranges.
    const SensedQuantities q{-0.01 + 0.0071234567 * kd, 0.123456789e-3 * kd - 1e-3,
                             -6000.0 + 577.777777 * kd, 212.34567e5 + kd,
                             -0.123e5 + 1.1e-3 * kd,    1e-7 * std::sqrt(kd + 2.0),
                             250e5 * std::sin(kd),      0.031 * std::cos(kd)};
    model.sample(q, k, kd * kPeriod, frame);
    SCOPED_TRACE("period " + std::to_string(k));
    EXPECT_TRUE(same_bits(frame.piston_position_m, q.piston_position_m));
    EXPECT_TRUE(same_bits(frame.spool_position_m, q.spool_position_m));
    EXPECT_TRUE(same_bits(frame.force_N, q.rod_force_N));
    EXPECT_TRUE(same_bits(frame.supply_pressure_Pa, q.supply_pressure_Pa));
    EXPECT_TRUE(same_bits(frame.return_pressure_Pa, q.return_pressure_Pa));
    EXPECT_TRUE(same_bits(frame.chamber_pressure_1_Pa, q.chamber_pressure_1_Pa));
    EXPECT_TRUE(same_bits(frame.chamber_pressure_2_Pa, q.chamber_pressure_2_Pa));
    EXPECT_TRUE(same_bits(frame.motor_current_A, q.motor_current_A));
    EXPECT_EQ(frame.position_sample_count, k + 1);  // every period
    EXPECT_EQ(frame.saturated, 0u);
  }
}

// ---------------------------------------------------------------------------------------------
// Noise

SensorParams noisy_sensors(unsigned seed) {
  SensorParams params = default_sensors();
  params.noise_enabled = true;
  params.noise_seed = seed;
  params.position_noise_std_m = 1e-6;
  return params;
}

std::vector<SensorFrame> run_noisy(const SensorParams& params, int periods) {
  SensorModel model(params, kStroke, kPeriod);
  std::vector<SensorFrame> frames;
  SensorFrame frame;
  for (int k = 0; k < periods; ++k) {
    model.sample(inside(), static_cast<std::uint64_t>(k), k * kPeriod, frame);
    frames.push_back(frame);
  }
  return frames;
}

TEST(SensorModelNoise, SameSeedSameFramesDifferentSeedDifferent) {
  const auto a = run_noisy(noisy_sensors(7), 200);
  const auto b = run_noisy(noisy_sensors(7), 200);
  const auto c = run_noisy(noisy_sensors(8), 200);
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_frame(a[i], b[i])) << "period " << i;
    if (!same_frame(a[i], c[i])) ++differing;
  }
  EXPECT_GT(differing, 150);
}

TEST(SensorModelNoise, NoiseOffMeansRepeatableReadings) {
  SensorParams params = noisy_sensors(7);
  params.noise_enabled = false;
  const auto frames = run_noisy(params, 50);
  for (const auto& f : frames) {
    EXPECT_EQ(f.chamber_pressure_1_Pa, frames.front().chamber_pressure_1_Pa);
    EXPECT_EQ(f.force_N, frames.front().force_N);
    EXPECT_EQ(f.piston_position_m, frames.front().piston_position_m);
  }
}

TEST(SensorModelNoise, ErrorSpreadIsNoiseCombinedWithQuantisation) {
  const SensorParams params = noisy_sensors(12345);
  SensorModel model(params, kStroke, kPeriod);
  // Constant inputs off the code grid, far from the range ends.
  SensedQuantities q{0.0503217, 0.1234e-3, 1234.567, 150.1234e5,
                     3.21e5,    80.777e5,  60.3e5,   5.4321e-3};

  struct Stats {
    double sum = 0.0;
    double sum_sq = 0.0;
  };
  constexpr int kSamples = 20000;
  Stats channel_stats[std::size(kChannels)];
  Stats position_stats;
  SensorFrame frame;
  for (int i = 0; i < kSamples; ++i) {
    // Every call on an encoder period, so the position is a fresh noisy sample each time.
    model.sample(q, 10u * static_cast<std::uint64_t>(i), 0.0, frame);
    for (std::size_t c = 0; c < std::size(kChannels); ++c) {
      const double e = frame.*kChannels[c].output - q.*kChannels[c].input;
      channel_stats[c].sum += e;
      channel_stats[c].sum_sq += e * e;
    }
    const double e = frame.piston_position_m - q.piston_position_m;
    position_stats.sum += e;
    position_stats.sum_sq += e * e;
    ASSERT_EQ(frame.saturated, 0u);
  }
  const auto check = [](const char* name, const Stats& s, double noise_std, double step) {
    SCOPED_TRACE(name);
    const double mean = s.sum / kSamples;
    const double variance = (s.sum_sq - kSamples * mean * mean) / (kSamples - 1);
    const double expected = std::sqrt(noise_std * noise_std + step * step / 12.0);
    EXPECT_NEAR(std::sqrt(variance), expected, 0.10 * expected);
    EXPECT_NEAR(mean, 0.0, 0.05 * expected);  // unbiased
  };
  for (std::size_t c = 0; c < std::size(kChannels); ++c) {
    const AnalogChannelParams& ch = params.*kChannels[c].params;
    check(kChannels[c].name, channel_stats[c], ch.noise_std, step_of(ch));
  }
  check("position", position_stats, params.position_noise_std_m, params.position_resolution_m);
}

// ---------------------------------------------------------------------------------------------
// Through the simulated plant

TEST(SensorModelPlant, SupplyPressureReadsFullScaleAndIsFlagged) {
  const PlantParams params = default_plant_params();
  ASSERT_EQ(params.fluid.supply_pressure_Pa, params.sensors.pressure.max);
  SimulatedPlant plant(params);
  for (int k = 0; k < 25; ++k) {
    SCOPED_TRACE("period " + std::to_string(k));
    const SensorFrame& f = plant.sensor_frame();
    EXPECT_EQ(f.supply_pressure_Pa, 200e5);
    EXPECT_NE(f.saturated & kSaturatedSupplyPressure, 0u);
    EXPECT_EQ(f.saturated & (kSaturatedPosition | kSaturatedReturnPressure), 0u);
    EXPECT_NEAR(f.piston_position_m, 0.5 * params.geometry.stroke_m, 0.5e-6);
    plant.advance();
  }
}

}  // namespace
}  // namespace isa::plant
