// SimulatedPlant's fixed-step RK4 against a tight CVODE solution of the same right-hand side
// (tests/support/cvode_reference.hpp), over 0.5 s of aggressive open-loop spool motion from
// mid-stroke with the default parameters (77 kg): full-range spool steps every 5..20 ms and a
// 40 Hz full-amplitude sine. The piston roams over 22..75 mm and stays inside 5..95 mm
// (checked), so the end stops are not part of this scenario; ReferenceSolverEndStop covers them.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "cvode_reference.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::reference {
namespace {

using plant::StateVector;

constexpr double kReferenceRtol = 1e-10;
constexpr double kPositionTolerance_m = 1e-6;  // 1 um
constexpr double kPressureTolerance_Pa = 1e4;  // 0.1 bar

class ReferenceSolverTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_ = plant::default_plant_params();
    demands_ = aggressive_spool_demands(params_);
    const auto start = std::chrono::steady_clock::now();
    reference_ = simulate_cvode(params_, demands_, kReferenceRtol, -1.0, &stats_);
    reference_seconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rk4_ = simulate_rk4(params_, demands_);
  }

  static double period() { return params_.integration.control_period_s; }

  static plant::PlantParams params_;
  static std::vector<double> demands_;
  static std::vector<StateVector> reference_;
  static std::vector<StateVector> rk4_;
  static CvodeStats stats_;
  static double reference_seconds_;
};

plant::PlantParams ReferenceSolverTest::params_;
std::vector<double> ReferenceSolverTest::demands_;
std::vector<StateVector> ReferenceSolverTest::reference_;
std::vector<StateVector> ReferenceSolverTest::rk4_;
CvodeStats ReferenceSolverTest::stats_;
double ReferenceSolverTest::reference_seconds_ = 0.0;

TEST_F(ReferenceSolverTest, ScenarioIsAggressiveAndStaysOffTheEndStops) {
  ASSERT_EQ(reference_.size(), 5000u);
  double min_y = HUGE_VAL, max_y = -HUGE_VAL, peak_speed = 0.0, peak_spool = 0.0;
  for (const StateVector& x : reference_) {
    min_y = std::min(min_y, x[plant::kPistonPosition]);
    max_y = std::max(max_y, x[plant::kPistonPosition]);
    peak_speed = std::max(peak_speed, std::abs(x[plant::kPistonVelocity]));
    peak_spool = std::max(peak_spool, std::abs(x[plant::kSpoolPosition]));
  }
  std::cout << "scenario: piston " << min_y * 1e3 << " .. " << max_y * 1e3 << " mm, peak speed "
            << peak_speed << " m/s, peak spool " << peak_spool * 1e3 << " mm\n";
  EXPECT_GT(min_y, 5e-3);
  EXPECT_LT(max_y, 95e-3);
  EXPECT_GT(peak_speed, 0.2);  // fast motion, both ways
  EXPECT_GT(peak_spool, 0.95 * params_.valve.spool_range_m);
}

// Largest chamber pressure error over the periods where both solutions are at least 2 bar
// above the cavitation floor: tells a floor-entry transient from a general accuracy problem.
double pressure_error_off_floor_Pa(const std::vector<StateVector>& x,
                                   const std::vector<StateVector>& reference) {
  double worst = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    for (const int c : {plant::kChamberPressure1, plant::kChamberPressure2}) {
      if (std::min(x[k][c], reference[k][c]) < 2e5) continue;
      worst = std::max(worst, std::abs(x[k][c] - reference[k][c]));
    }
  }
  return worst;
}

TEST_F(ReferenceSolverTest, Rk4MatchesCvodeWithin1umAnd0p1bar) {
  const TrajectoryError e = max_error(rk4_, reference_, period());
  const double off_floor_Pa = pressure_error_off_floor_Pa(rk4_, reference_);
  std::cout << "RK4 (" << params_.integration.substeps << " substeps) vs CVODE rtol "
            << kReferenceRtol << ": position " << e.position_m * 1e9
            << " nm (t = " << e.position_time_s << " s), pressure " << e.pressure_Pa
            << " Pa (t = " << e.pressure_time_s << " s; " << off_floor_Pa
            << " Pa where both chambers are > 2 bar), velocity " << e.velocity_m_s * 1e3
            << " mm/s, spool " << e.spool_m * 1e9 << " nm\n"
            << "CVODE reference: " << reference_seconds_ << " s, " << stats_.steps << " steps, "
            << stats_.rhs_evals << " rhs evals, " << stats_.jacobian_evals << " Jacobians, "
            << stats_.reinits << " re-inits (" << stats_.events << " constraint events), "
            << stats_.error_test_fails << " error test fails, " << stats_.nonlinear_conv_fails
            << " Newton failures\n";
  RecordProperty("substeps", params_.integration.substeps);
  RecordProperty("max_position_error_m", std::to_string(e.position_m));
  RecordProperty("max_pressure_error_Pa", std::to_string(e.pressure_Pa));
  RecordProperty("max_pressure_error_off_floor_Pa", std::to_string(off_floor_Pa));
  RecordProperty("cvode_reference_seconds", std::to_string(reference_seconds_));
  ASSERT_TRUE(e.finite);
  EXPECT_LT(e.position_m, kPositionTolerance_m) << "at t = " << e.position_time_s << " s";
  EXPECT_LT(e.pressure_Pa, kPressureTolerance_Pa)
      << "at t = " << e.pressure_time_s << " s; where both solutions are more than 2 bar above "
      << "the cavitation floor the largest error is " << off_floor_Pa << " Pa";
}

// Without project(), CVODE's states may only graze the constraints the right-hand side holds
// by itself (rate limit, presliding bound, cavitation floor), never run through them.
TEST_F(ReferenceSolverTest, CvodeStaysOnTheConstraintsWithoutProjection) {
  const plant::PlantModel model(params_);
  double worst = 0.0;
  for (const StateVector& x : reference_) {
    worst = std::max(worst, state_constraint_violation(model, x));
  }
  std::cout << "CVODE largest relative constraint violation: " << worst << "\n";
  EXPECT_LT(worst, 1e-6);
}

// The reference is converged: even a tenfold looser tolerance stays within a tenth of the
// tolerances RK4 is held to, and CVODE's error shrinks with its tolerance. (Tighter than
// 1e-10, CVODE reaches its minimum step at the gas-release model's kink where a chamber on
// the cavitation floor starts to fill.)
TEST_F(ReferenceSolverTest, ReferenceIsConverged) {
  const std::vector<StateVector> looser = simulate_cvode(params_, demands_, 10.0 * kReferenceRtol);
  const TrajectoryError e = max_error(reference_, looser, period());
  std::cout << "CVODE rtol " << kReferenceRtol << " vs " << 10.0 * kReferenceRtol << ": position "
            << e.position_m * 1e9 << " nm, pressure " << e.pressure_Pa << " Pa\n";
  EXPECT_LT(e.position_m, 0.1 * kPositionTolerance_m);
  EXPECT_LT(e.pressure_Pa, 0.1 * kPressureTolerance_Pa);
}

// End-stop contact, which the aggressive scenario avoids: 80 ms of full retraction from 10 mm
// into the stop, then 70 ms of full extension. The impact is a first-order event for RK4 (the
// contact starts inside a step), so the default sub-steps are only reported; CVODE's contact
// handling is checked against RK4 with 400 sub-steps.
TEST(ReferenceSolverEndStop, ImpactAgreesWithFinelySubsteppedRk4) {
  const plant::PlantParams params = plant::default_plant_params();
  std::vector<double> demands(1500, -params.valve.spool_range_m);
  std::fill(demands.begin() + 800, demands.end(), params.valve.spool_range_m);
  constexpr double kStart_m = 0.010;
  CvodeStats stats;
  const std::vector<StateVector> reference =
      simulate_cvode(params, demands, kReferenceRtol, kStart_m, &stats);
  double min_y = HUGE_VAL;
  for (const StateVector& x : reference) min_y = std::min(min_y, x[plant::kPistonPosition]);
  EXPECT_LT(min_y, -10e-6);  // it did hit the stop (1e9 N/m)

  plant::PlantParams fine = params;
  fine.integration.substeps = 400;
  const double period = params.integration.control_period_s;
  const TrajectoryError e_fine =
      max_error(simulate_rk4(fine, demands, kStart_m), reference, period);
  const TrajectoryError e = max_error(simulate_rk4(params, demands, kStart_m), reference, period);
  std::cout << "end-stop impact (penetration " << -min_y * 1e6 << " um, " << stats.events
            << " CVODE constraint events): RK4 " << params.integration.substeps
            << " substeps: position " << e.position_m * 1e9 << " nm, pressure " << e.pressure_Pa
            << " Pa; 400 substeps: " << e_fine.position_m * 1e9 << " nm, " << e_fine.pressure_Pa
            << " Pa\n";
  EXPECT_LT(e_fine.position_m, 0.1e-6);
  EXPECT_LT(e_fine.pressure_Pa, 2e3);
}

// Starting on the stop: the rest state at 0 mm presses the piston into it (the leakage
// equilibrium pressures give a net retracting force), so CVODE must start in contact.
TEST(ReferenceSolverEndStop, StartOnTheStop) {
  const plant::PlantParams params = plant::default_plant_params();
  const std::vector<double> demands(300, params.valve.spool_range_m);
  const std::vector<StateVector> reference = simulate_cvode(params, demands, kReferenceRtol, 0.0);
  const TrajectoryError e =
      max_error(simulate_rk4(params, demands, 0.0), reference, params.integration.control_period_s);
  EXPECT_LT(e.position_m, kPositionTolerance_m);
  EXPECT_LT(e.pressure_Pa, kPressureTolerance_Pa);
}

// Both solvers see the delayed valve input on the same grid: a step commanded in period 0
// reaches the spool after delay / period periods (2 with the 0.2 ms default), not earlier.
TEST(ReferenceSolverDelay, SameTransportDelayAsSimulatedPlant) {
  const plant::PlantParams params = plant::default_plant_params();
  const auto delay_periods =
      static_cast<int>(std::lround(params.valve.delay_s / params.integration.control_period_s));
  ASSERT_GE(delay_periods, 1);
  plant::SimulatedPlant rk4(params);
  CvodeReference cvode(params, kReferenceRtol);
  rk4.apply_valve_command(params.valve.spool_range_m);
  cvode.apply_valve_command(params.valve.spool_range_m);
  for (int k = 0; k < delay_periods; ++k) {
    rk4.advance();
    cvode.advance();
    EXPECT_EQ(rk4.state()[plant::kSpoolPosition], 0.0) << "period " << k;
    EXPECT_EQ(cvode.state()[plant::kSpoolPosition], 0.0) << "period " << k;
  }
  rk4.advance();
  cvode.advance();
  EXPECT_GT(rk4.state()[plant::kSpoolPosition], 0.0);
  EXPECT_NEAR(cvode.state()[plant::kSpoolPosition], rk4.state()[plant::kSpoolPosition],
              1e-3 * rk4.state()[plant::kSpoolPosition]);
  EXPECT_DOUBLE_EQ(cvode.time_s(), rk4.time_s());
}

}  // namespace
}  // namespace isa::reference
