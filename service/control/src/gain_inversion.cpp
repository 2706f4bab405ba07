#include "isa/control/gain_inversion.hpp"

#include <algorithm>
#include <cmath>

namespace isa::control {
namespace {

// The end point of a secant from x_b over [x_b, x_max] of the land's area curve that
// minimises the worst relative error of the line against the curve (grid search; runs once).
double best_secant_end(const plant::SpoolLand& land, double x_max) {
  const double x_b = land.params().dual_gain_breakpoint_m;
  const double a_b = land.area_m2(x_b);
  double best_end = x_max;
  double best_error = 1e300;
  constexpr int kGrid = 200;
  for (int i = 1; i <= kGrid; ++i) {
    const double end = x_b + (x_max - x_b) * i / kGrid;
    const double slope = (land.area_m2(end) - a_b) / (end - x_b);
    double worst = 0.0;
    for (int j = 1; j <= kGrid; ++j) {
      const double x = x_b + (x_max - x_b) * j / kGrid;
      worst =
          std::max(worst, std::abs(a_b + slope * (x - x_b) - land.area_m2(x)) / land.area_m2(x));
    }
    if (worst < best_error) {
      best_error = worst;
      best_end = end;
    }
  }
  return best_end;
}

}  // namespace

double PiecewiseGain::evaluate(double u) const {
  const auto& b = breakpoint_m;
  const auto& v = value_1_s3;
  const auto& k = gradient_1_s3_m;
  if (u >= 0.0) {
    if (u <= b[0]) return k[0] * u;
    if (u <= b[1]) return v[0] + k[1] * (u - b[0]);
    return v[1] + k[2] * (u - b[1]);
  }
  if (u >= b[2]) return k[3] * u;
  if (u >= b[3]) return v[2] + k[4] * (u - b[2]);
  return v[3] + k[5] * (u - b[3]);
}

ControlGainModel::ControlGainModel(const NominalModel& model)
    : model_(&model),
      orifice_(model.flow_constant(), model.params().fluid.laminar_transition_pressure_Pa),
      reference_gradient_(0.0),
      anchor_3_(best_secant_end(model.land_d(), model.spool_range_m())),
      anchor_6_(-best_secant_end(model.land_c(), model.spool_range_m())) {
  const double ps = model.params().fluid.supply_pressure_Pa;
  const GainConditions reference{0.5 * model.stroke_m(), 0.5 * ps, 0.5 * ps, ps,
                                 model.params().fluid.return_pressure_Pa};
  const double x_t = model.land_d().params().leakage_breakpoint_m;
  const double x_b = model.land_d().params().dual_gain_breakpoint_m;
  reference_gradient_ = (b_hat(reference, x_b) - b_hat(reference, x_t)) / (x_b - x_t);
}

double GainCurve::value(double u) const {
  // Eq. (35) with Eq. (3): positive spool opens d (supply->1) and a (2->return).
  const NominalModel& m = *model;
  return c_d * m.land_d().area_m2(u) - c_c * m.land_c().area_m2(-u) + c_a * m.land_a().area_m2(u) -
         c_b * m.land_b().area_m2(-u);
}

GainCurve::ValueAndSlope GainCurve::value_and_slope(double u) const {
  const NominalModel& m = *model;
  const auto d = m.land_d().area_and_gradient(u);
  const auto c = m.land_c().area_and_gradient(-u);
  const auto a = m.land_a().area_and_gradient(u);
  const auto b = m.land_b().area_and_gradient(-u);
  return {c_d * d.area_m2 - c_c * c.area_m2 + c_a * a.area_m2 - c_b * b.area_m2,
          c_d * d.gradient_m2_m + c_c * c.gradient_m2_m + c_a * a.gradient_m2_m +
              c_b * b.gradient_m2_m};
}

GainCurve GainCurve::monotone() const {
  return {model, std::max(c_d, 0.0), std::max(c_c, 0.0), std::max(c_a, 0.0), std::max(c_b, 0.0)};
}

GainCurve ControlGainModel::curve(const GainConditions& c) const {
  const NominalModel& m = *model_;
  const double p1 = c.chamber_pressure_1_Pa;
  const double p2 = c.chamber_pressure_2_Pa;
  const double ps = c.supply_pressure_Pa;
  const double pr = c.return_pressure_Pa;
  const double beta_over_m = m.bulk_modulus_Pa() / m.mass_kg();
  const double chamber_1 = beta_over_m * m.piston_area_m2() / m.volume_1_m3(c.position_m);
  const double chamber_2 = beta_over_m * m.annulus_area_m2() / m.volume_2_m3(c.position_m);
  // Flow per unit area of each land (Eq. 3), weighted by its chamber's term of Eq. (35).
  return {model_, chamber_1 * orifice_.flow_m3_s(1.0, ps - p1),
          chamber_1 * orifice_.flow_m3_s(1.0, p1 - pr),
          chamber_2 * orifice_.flow_m3_s(1.0, p2 - pr),
          chamber_2 * orifice_.flow_m3_s(1.0, ps - p2)};
}

PiecewiseGain ControlGainModel::linearise(const GainConditions& c) const {
  const NominalModel& m = *model_;
  PiecewiseGain pw{};
  pw.breakpoint_m = {
      m.land_d().params().leakage_breakpoint_m, m.land_d().params().dual_gain_breakpoint_m,
      -m.land_c().params().leakage_breakpoint_m, -m.land_c().params().dual_gain_breakpoint_m};
  // Secant points, outwards from 0 on each side: {0, u_b1, u_b2, anchor}.
  const std::array<double, 4> positive = {0.0, pw.breakpoint_m[0], pw.breakpoint_m[1], anchor_3_};
  const std::array<double, 4> negative = {0.0, pw.breakpoint_m[2], pw.breakpoint_m[3], anchor_6_};
  const double floor = min_gradient_1_s3_m();
  const GainCurve gain = curve(c);
  const auto side = [&](const std::array<double, 4>& ends, int first_region, int first_value) {
    double value = 0.0;  // b_pw(0) = 0
    double b_previous = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double b_end = gain.value(ends[i + 1]);
      const double secant = (b_end - (i == 0 ? 0.0 : b_previous)) / (ends[i + 1] - ends[i]);
      const double gradient = std::max(secant, floor);
      pw.gradient_1_s3_m[first_region + i] = gradient;
      value += gradient * (ends[i + 1] - ends[i]);
      if (i < 2) pw.value_1_s3[first_value + i] = value;
      b_previous = b_end;
    }
  };
  side(positive, 0, 0);
  side(negative, 3, 2);
  return pw;
}

GainInverse ControlGainModel::invert(const PiecewiseGain& pw, double x) {
  const auto& b = pw.breakpoint_m;
  const auto& v = pw.value_1_s3;
  const auto& k = pw.gradient_1_s3_m;
  if (x >= 0.0) {
    if (x <= v[0]) return {x / k[0], 1};
    if (x <= v[1]) return {(x - v[0]) / k[1] + b[0], 2};  // the paper's typo: compare with b(u_b2)
    return {(x - v[1]) / k[2] + b[1], 3};
  }
  if (x >= v[2]) return {x / k[3], 4};
  if (x >= v[3]) return {(x - v[2]) / k[4] + b[2], 5};
  return {(x - v[3]) / k[5] + b[3], 6};
}

}  // namespace isa::control
