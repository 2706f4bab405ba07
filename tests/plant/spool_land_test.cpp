// Land areas (Eq. 2) and orifice flow (Eq. 3-4).
#include "isa/plant/spool_land.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "isa/plant/parameters.hpp"

namespace isa::plant {
namespace {

constexpr double kLitresPerMinute = 1e-3 / 60.0;

TEST(SpoolLand, LinearAreaAlonePassesRatedFlowAt35BarPerEdge) {
  const PlantParams p = default_plant_params();
  const SpoolLand land(p.valve.land_d);
  const Orifice orifice(p.fluid.flow_constant(), p.fluid.laminar_transition_pressure_Pa);
  const double full = p.valve.spool_range_m;
  // Paper: 7 L/min nominal; the rating convention is 35 bar across each metering edge.
  const double edge_flow = orifice.flow_m3_s(land.edge_area_m2(full), 35e5) / kLitresPerMinute;
  EXPECT_NEAR(edge_flow, 7.0, 0.05);
  // With the body's series orifice the effective rated flow is lower: 4.80 L/min documented
  // in plant/config/isa-plant.yaml.
  const double effective = orifice.flow_m3_s(land.area_m2(full), 35e5) / kLitresPerMinute;
  EXPECT_NEAR(effective, 4.80, 0.02);
}

TEST(SpoolLand, AreaIsContinuousAndIncreasingAcrossAllRegions) {
  const LandParams p = default_plant_params().valve.land_a;
  const SpoolLand land(p);
  for (const double x : {p.leakage_breakpoint_m, p.dual_gain_breakpoint_m}) {
    const double below = land.area_m2(x - 1e-12);
    const double above = land.area_m2(x + 1e-12);
    EXPECT_NEAR(above, below, 1e-6 * below) << "at x = " << x;
  }
  double previous = land.area_m2(-0.6e-3);
  for (double x = -0.6e-3; x <= 0.6e-3; x += 1e-7) {
    const double a = land.area_m2(x);
    EXPECT_GE(a, previous) << "at x = " << x;
    previous = a;
  }
}

TEST(SpoolLand, RegionsFollowEquation2) {
  const LandParams p = default_plant_params().valve.land_a;
  const SpoolLand land(p);
  const double k = 1.0 / (p.leakage_breakpoint_m - p.overlap_m);
  const double gamma = p.area_gradient_m2_m / k * std::exp(-k * p.leakage_breakpoint_m);
  EXPECT_NEAR(land.edge_area_m2(0.0), gamma, 1e-12 * gamma);  // Eq. (2a) at the centre
  const double x_lin = 0.1e-3;
  EXPECT_NEAR(land.edge_area_m2(x_lin), p.area_gradient_m2_m * (x_lin - p.overlap_m), 1e-18);
  // Beyond x_b the gradient is gain_ratio times w1.
  const double slope = (land.edge_area_m2(0.5e-3) - land.edge_area_m2(0.4e-3)) / 0.1e-3;
  EXPECT_NEAR(slope / p.area_gradient_m2_m, p.gain_ratio, 1e-9);
  // Series saturation: the effective area never exceeds the body orifice.
  EXPECT_LT(land.area_m2(0.6e-3), p.saturation_area_m2);
}

TEST(SpoolLand, AnalyticGradientMatchesFiniteDifference) {
  const SpoolLand land(default_plant_params().valve.land_c);
  for (const double x : {-0.2e-3, 0.0, 0.015e-3, 0.05e-3, 0.3e-3, 0.59e-3}) {
    const double h = 1e-10;
    const double numeric = (land.area_m2(x + h) - land.area_m2(x - h)) / (2.0 * h);
    EXPECT_NEAR(land.area_gradient_m2_m(x), numeric, 1e-5 * std::abs(numeric) + 1e-15) << x;
    // The combined evaluation gives the same area (to rounding).
    EXPECT_NEAR(land.area_and_gradient(x).area_m2, land.area_m2(x), 1e-15 * land.area_m2(x)) << x;
  }
}

TEST(Orifice, LaminarBlendMatchesTurbulentLawInValueAndSlope) {
  const double kv = 0.0294;
  const double dpt = 1e5;
  const Orifice orifice(kv, dpt);
  const double area = 1e-6;
  const double turbulent = kv * area * std::sqrt(dpt);
  EXPECT_NEAR(orifice.flow_m3_s(area, dpt * (1.0 - 1e-12)), turbulent, 1e-9 * turbulent);
  const double h = 1.0;
  const double slope_in = (orifice.flow_m3_s(area, dpt) - orifice.flow_m3_s(area, dpt - h)) / h;
  const double slope_out = (orifice.flow_m3_s(area, dpt + h) - orifice.flow_m3_s(area, dpt)) / h;
  EXPECT_NEAR(slope_in, slope_out, 1e-4 * slope_out);
  EXPECT_DOUBLE_EQ(orifice.flow_m3_s(area, -3e5), -orifice.flow_m3_s(area, 3e5));
  EXPECT_DOUBLE_EQ(orifice.flow_m3_s(area, 0.0), 0.0);
  EXPECT_NEAR(orifice.flow_m3_s(area, 50e5), kv * area * std::sqrt(50e5), 1e-18);
}

}  // namespace
}  // namespace isa::plant
