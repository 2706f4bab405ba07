// SMC tuning: validation at the boundary, bumpless changes while running, no allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "allocation_counter.hpp"
#include "closed_loop.hpp"
#include "isa/control/sliding_mode_controller.hpp"
#include "validation_message.hpp"

namespace isa::control {
namespace {

using testing::validation_message;

TEST(SmcTuning, DefaultsAreThePapersAndValid) {
  const SmcTuning t;
  EXPECT_DOUBLE_EQ(t.lambda_rad_s, 2.0 * std::numbers::pi * 45.0);
  EXPECT_DOUBLE_EQ(t.eta_m_s3, 500.0);
  EXPECT_DOUBLE_EQ(t.gain_bound, 1.48);
  EXPECT_DOUBLE_EQ(t.g_factor, 0.32);
  EXPECT_EQ(t.inversion, GainInversionKind::kPiecewise);
  EXPECT_EQ(validation_message(t), "");
}

TEST(SmcTuning, InversionOutsideTheEnumIsRejectedNamingTheAllowedValues) {
  SmcTuning t;
  t.inversion = GainInversionKind::kExact;
  EXPECT_EQ(validation_message(t), "");
  EXPECT_STREQ(to_string(GainInversionKind::kExact), "exact");
  EXPECT_STREQ(to_string(GainInversionKind::kPiecewise), "piecewise");
  t.inversion = static_cast<GainInversionKind>(2);  // e.g. a number off the wire
  EXPECT_NE(validation_message(t).find("inversion = 2 is not one of: 0 (piecewise), 1 (exact)"),
            std::string::npos)
      << validation_message(t);
}

TEST(SmcTuning, RejectionNamesFieldValueAndRange) {
  SmcTuning t;
  t.lambda_rad_s = -1.0;
  EXPECT_NE(validation_message(t).find("lambda_rad_s = -1 is outside the allowed range [0.001, "),
            std::string::npos)
      << validation_message(t);
  t = SmcTuning{};
  t.lambda_rad_s = 2.0 * SmcTuning::kMaxLambda_rad_s;
  EXPECT_NE(validation_message(t).find("lambda_rad_s"), std::string::npos);
  t = SmcTuning{};
  t.gain_bound = 0.9;
  EXPECT_NE(validation_message(t).find("gain_bound = 0.9 is outside the allowed range [1, 10]"),
            std::string::npos);
  t = SmcTuning{};
  t.eta_m_s3 = -5.0;
  EXPECT_NE(validation_message(t).find("eta_m_s3 = -5"), std::string::npos);
  t = SmcTuning{};
  t.g_factor = NAN;
  EXPECT_NE(validation_message(t).find("g_factor = nan"), std::string::npos);
  // Constructing or retuning with a bad tuning throws; the controller keeps its tuning.
  const NominalModel model(plant::default_plant_params());
  EXPECT_THROW(SlidingModeController(model, t), config::ConfigError);
  SlidingModeController smc(model, SmcTuning{});
  EXPECT_THROW(smc.set_tuning(t), config::ConfigError);
  EXPECT_DOUBLE_EQ(smc.target_tuning().g_factor, 0.32);
}

// Largest period-to-period change of the spool demand in a window around t_change.
TEST(SmcTuning, ChangeWhileTrackingIsBumpless) {
  // Track a 5 Hz, 1 mm sine (non-zero errors, so lambda matters), retune lambda from 30 to
  // 45 Hz and eta by 10x at t = 0.15 s. The spool demand must not step at the change: its
  // largest period-to-period change around the switch stays within what steady tracking
  // produces with either tuning.
  testing::LoopConfig config;
  config.tuning.smc.lambda_rad_s = 2.0 * std::numbers::pi * 30.0;
  config.duration_s = 0.25;
  config.demand = [](double t) {
    const double w = 2.0 * std::numbers::pi * 5.0;
    return Demand{0.048 + 1e-3 * std::sin(w * t), 1e-3 * w * std::cos(w * t),
                  -1e-3 * w * w * std::sin(w * t), -1e-3 * w * w * w * std::cos(w * t)};
  };
  SmcTuning retuned;
  retuned.eta_m_s3 = 5000.0;
  config.on_period = [&](double t, loop::ClosedLoop& loop) {
    if (std::abs(t - 0.15) < 0.5e-4) {
      loop::ActiveTuning next = config.tuning;
      next.smc = retuned;
      loop.inbox().try_push(testing::tuning_command(config, next));
    }
  };
  const testing::LoopTrace trace = run_loop(config);
  const double before = testing::largest_spool_step(trace, 0.10, 0.149);
  const double around = testing::largest_spool_step(trace, 0.149, 0.17);
  const double after = testing::largest_spool_step(trace, 0.20, 0.25);
  std::cout << "largest spool step per period: before the retune " << before * 1e6
            << " um, around it " << around * 1e6 << " um, after it " << after * 1e6 << " um\n";
  EXPECT_LE(around, 1.5 * std::max(before, after));
}

TEST(SmcTuning, StepAllocatesNothing) {
  const NominalModel model(plant::default_plant_params());
  SlidingModeController smc(model, SmcTuning{});
  plant::SensorFrame frame;
  frame.chamber_pressure_1_Pa = 80e5;
  frame.chamber_pressure_2_Pa = 110e5;
  frame.supply_pressure_Pa = 200e5;
  frame.return_pressure_Pa = 1e5;
  smc.set_tuning(SmcTuning{});
  testing::AllocationCounter counter;
  double sink = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Demand d = testing::four_pole_step(i * 1e-4, 0.048, 0.004, 100.0);
    sink += smc.step(frame, {0.048 + 1e-6 * i, 0.01, 0.1}, d, 1e-4).spool_demand_m;
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace isa::control
