// Exact spool integration (Eq. 1 with the rate limit) against a very fine reference.
#include "isa/plant/spool_dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace isa::plant {
namespace {

// Reference: explicit midpoint with a 1 ns step and the rate limit applied as a clamp; its
// O(step) error at the switches is ~1e-13 m here.
void reference_advance(const ServovalveParams& p, double& x, double& v, double u, double dt) {
  const double h = 1e-9;
  const auto acc = [&](double xx, double vv) {
    double a = p.natural_frequency_rad_s * p.natural_frequency_rad_s * (u - xx) -
               2.0 * p.damping_ratio * p.natural_frequency_rad_s * vv;
    if ((vv >= p.rate_limit_m_s && a > 0.0) || (vv <= -p.rate_limit_m_s && a < 0.0)) a = 0.0;
    return a;
  };
  for (long i = 0; i < std::lround(dt / h); ++i) {
    const double vm = std::clamp(v + 0.5 * h * acc(x, v), -p.rate_limit_m_s, p.rate_limit_m_s);
    const double xm = x + 0.5 * h * v;
    x += h * vm;
    v = std::clamp(v + h * acc(xm, vm), -p.rate_limit_m_s, p.rate_limit_m_s);
  }
}

struct Case {
  const char* name;
  double demand_m;
};

class SpoolDynamicsExact : public ::testing::TestWithParam<Case> {};

TEST_P(SpoolDynamicsExact, MatchesFineReferenceThroughRateLimitEvents) {
  const ServovalveParams p = default_plant_params().valve;
  const double step = 12.5e-6;
  const SpoolDynamics spool(p, step);
  double x = -0.6e-3, v = 0.0, xr = x, vr = v;
  double worst = 0.0;
  bool limited = false;
  for (int i = 0; i < 800; ++i) {  // 10 ms: a full move and its settling
    spool.advance(x, v, GetParam().demand_m);
    reference_advance(p, xr, vr, GetParam().demand_m, step);
    worst = std::max(worst, std::abs(x - xr));
    limited = limited || std::abs(v) >= p.rate_limit_m_s;
    ASSERT_LE(std::abs(v), p.rate_limit_m_s * (1.0 + 1e-12));
  }
  EXPECT_LT(worst, 1e-11) << GetParam().name;  // 1e-11 m against a 1.2e-3 m move
  EXPECT_EQ(limited, std::abs(GetParam().demand_m + 0.6e-3) > 0.5e-3) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Moves, SpoolDynamicsExact,
                         ::testing::Values(Case{"small, linear", -0.55e-3},
                                           Case{"half range, rate limited", 0.0},
                                           Case{"full range, rate limited", 0.6e-3}));

}  // namespace
}  // namespace isa::plant
