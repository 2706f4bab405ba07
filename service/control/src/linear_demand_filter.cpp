#include "isa/control/linear_demand_filter.hpp"

#include <cmath>
#include <numbers>

namespace isa::control {

void LinearDemandFilter::Params::describe(config::FieldVisitor& v) {
  v.number("pole_frequency_hz", pole_frequency_hz, {0.01, 5000.0});
}

void LinearDemandFilter::Params::validate() const {
  config::validate_fields(*this, "linear demand filter");
}

namespace {
const LinearDemandFilter::Params& validated(const LinearDemandFilter::Params& params) {
  params.validate();
  return params;
}
}  // namespace

LinearDemandFilter::LinearDemandFilter(const Params& params)
    : params_(validated(params)), w_(2.0 * std::numbers::pi * params.pole_frequency_hz) {
  reset(0.0);
}

void LinearDemandFilter::update_transition(double dt_s) {
  const double p = w_ * dt_s;
  const double decay = std::exp(-p);
  taylor_ = {decay, decay * p, decay * p * p / 2.0, decay * p * p * p / 6.0};
  cached_dt_s_ = dt_s;
}

void LinearDemandFilter::update_output() {
  const auto& x = chain_;
  const double w = w_;
  output_.position_m = x[3];
  output_.velocity_m_s = w * (x[2] - x[3]);
  output_.acceleration_m_s2 = w * w * (x[1] - 2.0 * x[2] + x[3]);
  output_.jerk_m_s3 = w * w * w * (x[0] - 3.0 * x[1] + 3.0 * x[2] - x[3]);
}

const Demand& LinearDemandFilter::step(double raw_demand_m, double dt_s) {
  if (std::isfinite(raw_demand_m)) raw_m_ = raw_demand_m;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return output_;
  if (dt_s != cached_dt_s_) update_transition(dt_s);
  // e(t + h) = Phi e(t), Phi lower-triangular Toeplitz with entries taylor_[i - j].
  std::array<double, 4> e{};
  for (int i = 0; i < 4; ++i) e[i] = chain_[i] - raw_m_;
  for (int i = 3; i >= 0; --i) {
    double sum = 0.0;
    for (int j = 0; j <= i; ++j) sum += taylor_[i - j] * e[j];
    chain_[i] = raw_m_ + sum;
  }
  update_output();
  return output_;
}

void LinearDemandFilter::reset(const Demand& s) {
  const double w = w_;
  // Inverse of the map in update_output().
  chain_[3] = s.position_m;
  chain_[2] = chain_[3] + s.velocity_m_s / w;
  chain_[1] = s.acceleration_m_s2 / (w * w) + 2.0 * chain_[2] - chain_[3];
  chain_[0] = s.jerk_m_s3 / (w * w * w) + 3.0 * chain_[1] - 3.0 * chain_[2] + chain_[3];
  raw_m_ = s.position_m;
  update_output();
}

Demand four_pole_step_response(double t, double start_m, double amplitude_m, double pole_hz) {
  if (t <= 0.0) return {start_m, 0.0, 0.0, 0.0};
  const double w = 2.0 * std::numbers::pi * pole_hz;
  const double x = w * t;
  const double decay = std::exp(-x);
  return {start_m + amplitude_m * (1.0 - decay * (1.0 + x + x * x / 2.0 + x * x * x / 6.0)),
          amplitude_m * w * decay * x * x * x / 6.0,
          amplitude_m * w * w * decay * (x * x / 2.0 - x * x * x / 6.0),
          amplitude_m * w * w * w * decay * (x - x * x + x * x * x / 6.0)};
}

}  // namespace isa::control
