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
    trace.push_back({t, y, after ? 0.054 : 0.050, static_cast<std::uint64_t>(i)});
  }
  return trace;
}

TEST(StepResponse, FirstOrderRiseAndSettlingFromTheDemandsDeparture) {
  constexpr double kTau = 0.01;
  const auto analysis = isactl::analyse_step(first_order_trace(0.1, kTau, 0.4), 0.054);
  ASSERT_TRUE(analysis.response.has_value()) << analysis.why_not;
  const auto& response = analysis.response;
  EXPECT_EQ(response->missing_fraction, 0.0);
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
  const auto at_target = isactl::analyse_step(still, 0.05);
  EXPECT_FALSE(at_target.response.has_value());
  EXPECT_NE(at_target.why_not.find("sat at the target"), std::string::npos) << at_target.why_not;
  const auto elsewhere = isactl::analyse_step(still, 0.06);
  EXPECT_NE(elsewhere.why_not.find("never left its starting value"), std::string::npos);
  EXPECT_EQ(isactl::analyse_step({}, 0.05).why_not, "no telemetry arrived during the step");
}

// Issue 10 item 9: metrics missing say why. 40 % of the samples after the step's start lost
// (best-effort telemetry on a loaded host): no metrics, and the share named; 10 % lost: the
// metrics, with the loss reported.
TEST(StepResponse, LostTelemetryIsNamed) {
  const std::vector<TracePoint> full = first_order_trace(0.1, 0.01, 0.4);
  const auto thinned = [&](int drop_of_10) {
    std::vector<TracePoint> kept;
    for (const TracePoint& p : full)
      if (p.time_s <= 0.1 || static_cast<int>(p.sequence_number % 10) >= drop_of_10)
        kept.push_back(p);
    return kept;
  };
  const auto forty = isactl::analyse_step(thinned(4), 0.054);
  EXPECT_FALSE(forty.response.has_value());
  EXPECT_NE(forty.why_not.find("no telemetry for 40 % of the step"), std::string::npos)
      << forty.why_not;
  const auto ten = isactl::analyse_step(thinned(1), 0.054);
  ASSERT_TRUE(ten.response.has_value()) << ten.why_not;
  EXPECT_NEAR(ten.response->missing_fraction, 0.1, 0.01);
}

}  // namespace
