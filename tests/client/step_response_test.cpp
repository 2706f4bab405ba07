// analyse_step on synthetic traces: where the step starts (the demand's departure), and the
// metrics of a first-order response whose rise time is known in closed form.
#include "step_response.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using isactl::TracePoint;

// 1 kHz samples; the demand steps from 0.050 to 0.054 m at `step_s`; the position follows a
// first-order lag of time constant tau.
std::vector<TracePoint> first_order_trace(double step_s, double tau_s, double end_s) {
  std::vector<TracePoint> trace;
  for (int i = 0; i * 1e-3 <= end_s; ++i) {
    const double t = i * 1e-3;
    const bool after = t > step_s;
    const double y = after ? 0.050 + 0.004 * (1.0 - std::exp(-(t - step_s) / tau_s)) : 0.050;
    trace.push_back({t, y, after ? 0.054 : 0.050});
  }
  return trace;
}

TEST(StepResponse, FirstOrderRiseAndSettlingFromTheDemandsDeparture) {
  constexpr double kTau = 0.01;
  const auto response = isactl::analyse_step(first_order_trace(0.1, kTau, 0.4), 0.054);
  ASSERT_TRUE(response.has_value());
  EXPECT_NEAR(response->step_time_s, 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(response->start_m, 0.050);
  // 10-90 %: tau ln 9; 2 %: tau ln 50 (sampled at 1 ms: within a sample).
  EXPECT_NEAR(response->metrics.rise_time_s, kTau * std::log(9.0), 1e-3);
  EXPECT_NEAR(response->metrics.settling_time_s, kTau * std::log(50.0), 1e-3);
  EXPECT_NEAR(response->metrics.overshoot_pct, 0.0, 1e-9);
  EXPECT_TRUE(response->metrics.settled);
  EXPECT_NEAR(response->final_error_m, 0.0, 1e-9);
}

TEST(StepResponse, NoStepWhenTheDemandNeverMoves) {
  std::vector<TracePoint> still(100, TracePoint{0.0, 0.05, 0.05});
  for (std::size_t i = 0; i < still.size(); ++i) still[i].time_s = i * 1e-3;
  EXPECT_FALSE(isactl::analyse_step(still, 0.05).has_value());
  EXPECT_FALSE(isactl::analyse_step({}, 0.05).has_value());
}

}  // namespace
