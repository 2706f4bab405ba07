#include "isa/control/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>

namespace isa::control {
namespace {

double sgn(double x) {
  return static_cast<double>((x > 0.0) - (x < 0.0));
}
double square(double x) {
  return x * x;
}
// A cap of 0 (or non-positive) leaves the configured limit.
double capped(double limit, double cap) {
  return cap > 0.0 ? std::min(limit, cap) : limit;
}

// 8. Exact integration over h with u held; the result's jerk is u.
Demand integrate(const Demand& s, double u, double h) {
  return {
      s.position_m + s.velocity_m_s * h + s.acceleration_m_s2 * h * h / 2.0 + u * h * h * h / 6.0,
      s.velocity_m_s + s.acceleration_m_s2 * h + u * h * h / 2.0, s.acceleration_m_s2 + u * h, u};
}

// Integration over dt with u held, kept from carrying the acceleration past a limit: u is cut
// to land on the limit (within the jerk bound), and the landing is exact (the rounding of
// a + u dt snapped to the limit), so that along a plateau the law sees the limit itself and
// holds it with u = 0 rather than chattering inside it (see the header).
Demand advance(const Demand& s, double u, double dt, const MotionLimits& l) {
  if (!(dt > 0.0)) return s;
  const double big_u = l.jerk_m_s3;
  const double to_min = (l.min_acceleration_m_s2 - s.acceleration_m_s2) / dt;
  const double to_max = (l.max_acceleration_m_s2 - s.acceleration_m_s2) / dt;
  if (u < to_min && to_min <= big_u) {
    Demand next = integrate(s, to_min, dt);
    next.acceleration_m_s2 = l.min_acceleration_m_s2;
    return next;
  }
  if (u > to_max && to_max >= -big_u) {
    Demand next = integrate(s, to_max, dt);
    next.acceleration_m_s2 = l.max_acceleration_m_s2;
    return next;
  }
  return integrate(s, u, dt);
}

const ConstrainedTrajectoryGenerator::Params& validated(
    const ConstrainedTrajectoryGenerator::Params& params) {
  params.validate();
  return params;
}

}  // namespace

ZanasiMorselliGenerator::Law ZanasiMorselliGenerator::law(const Demand& state, double target_m,
                                                          const MotionLimits& limits) {
  const double big_u = limits.jerk_m_s3;
  // Normalised error coordinates (r' = r'' = 0).
  const double y = (state.position_m - target_m) / big_u;
  const double y1 = state.velocity_m_s / big_u;
  const double y2 = state.acceleration_m_s2 / big_u;
  const double y1_max = limits.max_velocity_m_s / big_u;
  const double y1_min = limits.min_velocity_m_s / big_u;
  const double y2_max = limits.max_acceleration_m_s2 / big_u;
  const double y2_min = limits.min_acceleration_m_s2 / big_u;

  // 1-2. Switching curve without acceleration limit.
  const double delta = y1 + y2 * std::abs(y2) / 2.0;
  const double s = sgn(delta);
  const double base = y2 * y2 + 2.0 * s * y1;  // >= 0 for s = sgn(delta); guarded for rounding
  const double root = std::max(0.0, 2.0 * base * base * base);
  const double sigma = y + s * y1 * y2 - (y2 * y2 * y2 / 6.0) * (1.0 - 3.0 * std::abs(s)) +
                       (s / 4.0) * std::sqrt(root);
  // 3-4. Surfaces with the acceleration limits reached.
  const double plus = y2 * y2 - 2.0 * y1;
  const double minus = y2 * y2 + 2.0 * y1;
  const double nu_plus =
      y - y2_max * plus / 4.0 - plus * plus / (8.0 * y2_max) - y2 * (3.0 * y1 - y2 * y2) / 3.0;
  const double nu_minus =
      y - y2_min * minus / 4.0 - minus * minus / (8.0 * y2_min) + y2 * (3.0 * y1 + y2 * y2) / 3.0;
  double surface = sigma;
  if (y2 <= y2_max && y1 <= y2 * y2 / 2.0 - y2_max * y2_max) {
    surface = nu_plus;
  } else if (y2 >= y2_min && y1 >= y2_min * y2_min - y2 * y2 / 2.0) {
    surface = nu_minus;
  }
  // 5. Position control.
  const double u_c = -big_u * sgn(surface != 0.0 ? surface : (delta != 0.0 ? delta : y2));
  // 6. Acceleration and velocity limits.
  const auto u_a = [&](double a) { return -big_u * sgn(y2 - a); };
  // On the curve delta_v = 0 (braking onto the velocity limit at -U) the tie-break y'' holds
  // u; "on" within 1e-12 of the terms, far below what a located switch resolves (~1e-6) and
  // far above the rounding a state exactly on the curve gathers along it, which would
  // otherwise flip u to +U for a sub-step and pass the limit by a h (0.14% at 40 m/s^2).
  const auto u_v_unsaturated = [&](double v) {
    const double delta_v = y2 * std::abs(y2) + 2.0 * (y1 - v);
    const double on_curve = 1e-12 * (y2 * y2 + 2.0 * (std::abs(y1) + std::abs(v)));
    return -big_u * sgn(std::abs(delta_v) > on_curve ? delta_v : y2);
  };
  const double u_v_min = u_v_unsaturated(y1_min);
  const double u_v_max = u_v_unsaturated(y1_max);
  const auto saturated = [&](double u) { return std::min(std::max(u, u_a(y2_min)), u_a(y2_max)); };
  // 7. Not std::clamp: the bounds may cross.
  return {std::min(std::max(u_c, saturated(u_v_min)), saturated(u_v_max)), u_c,
          u_v_min + 2.0 * u_v_max};
}

double ZanasiMorselliGenerator::jerk_command(const Demand& state, double target_m,
                                             const MotionLimits& limits) {
  return law(state, target_m, limits).jerk_m_s3;
}

ZanasiMorselliGenerator::ZanasiMorselliGenerator(int switch_refinement_iterations)
    : refinement_(std::max(switch_refinement_iterations, 0)) {}

void ZanasiMorselliGenerator::reset(const Demand& state) {
  state_ = state;
  state_.jerk_m_s3 = 0.0;
  cached_ = false;
  ahead_cached_ = false;
  quiet_ = {kQuietSubsteps, kQuietSubsteps};
}

ZanasiMorselliGenerator::Switch ZanasiMorselliGenerator::switch_between(const Law& before,
                                                                        const Law& after) {
  if (after.position_jerk_m_s3 != before.position_jerk_m_s3) return Switch::kSurface;
  if (after.jerk_m_s3 == before.jerk_m_s3) return Switch::kNone;
  return after.velocity_signature != before.velocity_signature ? Switch::kVelocityLimit
                                                               : Switch::kAccelerationLimit;
}

bool ZanasiMorselliGenerator::settled(const Demand& s, double target_m, double jerk_m_s3,
                                      double h) {
  const double band = kSettledBand * jerk_m_s3 * h;
  return std::abs(s.acceleration_m_s2) <= band && std::abs(s.velocity_m_s) <= band * h &&
         std::abs(s.position_m - target_m) <= band * h * h;
}

bool ZanasiMorselliGenerator::agrees(Switch kind, const Law& before, const Law& l) {
  // A surface crossing may come with a velocity-limit switch in the same sub-step; the
  // earlier counts.
  const bool same_velocity_law = l.velocity_signature == before.velocity_signature;
  if (kind == Switch::kSurface) {
    return l.position_jerk_m_s3 == before.position_jerk_m_s3 && same_velocity_law;
  }
  if (kind == Switch::kVelocityLimit) return same_velocity_law;
  return l.jerk_m_s3 == before.jerk_m_s3;
}

const Demand& ZanasiMorselliGenerator::substep(double target_m, const MotionLimits& limits,
                                               double h) {
  const bool reuse = cached_ && target_m == cached_target_m_ && limits == cached_limits_;
  const Law start = reuse ? cached_law_ : law(state_, target_m, limits);
  Demand next = advance(state_, start.jerk_m_s3, h, limits);
  // The look-ahead of the previous sub-step is this one's end when nothing changed since.
  Law end = reuse && ahead_cached_ && ahead_h_s_ == h ? ahead_law_ : law(next, target_m, limits);
  ahead_cached_ = false;
  // The law switched inside the sub-step: locate the instant to h / 2^n, hold u up to it and
  // the new u after it (see the header for which switches are located).
  const Switch kind = switch_between(start, end);
  bool locate = false;
  if (refinement_ > 0 && kind != Switch::kNone && !settled(next, target_m, limits.jerk_m_s3, h)) {
    if (kind == Switch::kSurface) {
      ahead_law_ = law(advance(next, end.jerk_m_s3, h, limits), target_m, limits);
      ahead_cached_ = true;
      ahead_h_s_ = h;
      locate = !agrees(kind, start, ahead_law_);
    } else {
      locate = quiet_[limit_index(kind)] >= kQuietSubsteps;
    }
  }
  for (const Switch limit : {Switch::kVelocityLimit, Switch::kAccelerationLimit}) {
    int& quiet = quiet_[limit_index(limit)];
    quiet = limit == kind ? 0 : std::min(quiet + 1, kQuietSubsteps);
  }
  // Bisection for the instant within `span` from `from`, with `u` held, where the law stops
  // agreeing with `before` in what switched (`what`).
  const auto locate_in = [&](const Demand& from, double u, double span, Switch what,
                             const Law& before) {
    double held = 0.0;
    double switched = span;
    for (int i = 0; i < refinement_; ++i) {
      const double mid = 0.5 * (held + switched);
      if (agrees(what, before, law(integrate(from, u, mid), target_m, limits))) {
        held = mid;
      } else {
        switched = mid;
      }
    }
    return switched;
  };
  if (locate) {
    const double switched = locate_in(state_, next.jerk_m_s3, h, kind, start);
    if (switched < h) {  // else the cut u held to the end (the limit is reached there)
      const Demand at_switch = integrate(state_, next.jerk_m_s3, switched);
      const Law there = law(at_switch, target_m, limits);
      next = advance(at_switch, there.jerk_m_s3, h - switched, limits);
      end = law(next, target_m, limits);
      ahead_cached_ = false;
      // A velocity limit reached and left in the same sub-step (a cruise of zero length: the
      // move just reaches the limit): the surface crossing is located too.
      if (kind == Switch::kVelocityLimit && switch_between(there, end) == Switch::kSurface) {
        const double left = h - switched;
        const double crossed = locate_in(at_switch, next.jerk_m_s3, left, Switch::kSurface, there);
        if (crossed < left) {
          const Demand at_crossing = integrate(at_switch, next.jerk_m_s3, crossed);
          next = advance(at_crossing, law(at_crossing, target_m, limits).jerk_m_s3, left - crossed,
                         limits);
          end = law(next, target_m, limits);
        }
      }
    }
  }
  state_ = next;
  cached_ = true;
  cached_law_ = end;
  cached_target_m_ = target_m;
  cached_limits_ = limits;
  return state_;
}

const Demand& ZanasiMorselliGenerator::step(double target_m, const MotionLimits& limits,
                                            double dt_s, int substeps) {
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) substep(target_m, limits, h);
  return state_;
}

void ConstrainedTrajectoryGenerator::Params::describe(config::FieldVisitor& v) {
  v.number("velocity_limit_m_s", velocity_limit_m_s, {1e-3, 10.0});
  v.number("jerk_limit_m_s3", jerk_limit_m_s3, {1.0, 1e6});
  v.integer("substeps", substeps, {1, 100});
  v.integer("switch_refinement_iterations", switch_refinement_iterations, {0, 30});
  v.number("series_filter_pole_hz", series_filter_pole_hz, {1.0, 5000.0});
  v.number("acceleration_floor_m_s2", acceleration_floor_m_s2, {1e-3, 100.0});
  v.number("acceleration_cap_m_s2", acceleration_cap_m_s2, {1e-3, 1e4});
}

void ConstrainedTrajectoryGenerator::Params::validate() const {
  Params copy = *this;
  config::RangeValidator validator("constrained trajectory");
  copy.describe(validator);
  if (acceleration_cap_m_s2 < acceleration_floor_m_s2) {
    validator.add_problem(
        "acceleration_cap_m_s2 = " + config::format_number(acceleration_cap_m_s2) +
        " must be at least acceleration_floor_m_s2 = " +
        config::format_number(acceleration_floor_m_s2));
  }
  validator.throw_if_problems();
}

ConstrainedTrajectoryGenerator::ConstrainedTrajectoryGenerator(const NominalModel& model,
                                                               const Params& params)
    : model_(&model),
      params_(validated(params)),
      full_area_d_m2_(model.land_d().area_m2(model.spool_range_m())),
      full_area_c_m2_(model.land_c().area_m2(model.spool_range_m())),
      full_area_b_m2_(model.land_b().area_m2(model.spool_range_m())),
      full_area_a_m2_(model.land_a().area_m2(model.spool_range_m())),
      generator_(params.switch_refinement_iterations),
      filter_(LinearDemandFilter::Params{params.series_filter_pole_hz}) {
  reset(0.0);
}

double ConstrainedTrajectoryGenerator::jerk_limit_m_s3() const {
  return capped(params_.jerk_limit_m_s3, caps_.jerk_m_s3);
}

MotionLimits ConstrainedTrajectoryGenerator::limits(double v, double ps, double pr) const {
  const plant::FluidParams& nominal = model_->params().fluid;
  if (!std::isfinite(ps)) ps = nominal.supply_pressure_Pa;
  if (!std::isfinite(pr)) pr = nominal.return_pressure_Pa;
  pr = std::min(pr, ps);
  const double m = model_->mass_kg();
  const double a1 = model_->piston_area_m2();
  const double a2 = model_->annulus_area_m2();
  const double kv = model_->flow_constant();
  const auto pressure = [&](double p) { return std::clamp(p, pr, ps); };
  double a_max = 0.0;
  double a_min = 0.0;
  if (v >= 0.0) {
    const double p1_max = pressure(ps - square(v * a1 / (kv * full_area_d_m2_)));  // Eq. (43)
    const double p2_min = pressure(pr + square(v * a2 / (kv * full_area_a_m2_)));  // Eq. (44)
    a_max = (p1_max * a1 - p2_min * a2) / m;                                       // Eq. (45)
    a_min = -(ps * a2 - pr * a1) / m;                                              // Table 6
  } else {
    const double p2_max = pressure(ps - square(v * a2 / (kv * full_area_b_m2_)));
    const double p1_min = pressure(pr + square(v * a1 / (kv * full_area_c_m2_)));
    a_min = (p1_min * a1 - p2_max * a2) / m;  // Table 6
    a_max = (ps * a1 - pr * a2) / m;          // Eq. (46)
  }
  const double floor = params_.acceleration_floor_m_s2;
  const double cap = params_.acceleration_cap_m_s2;
  MotionLimits out;
  const double velocity = capped(params_.velocity_limit_m_s, caps_.velocity_m_s);
  out.max_velocity_m_s = velocity;
  out.min_velocity_m_s = -velocity;
  out.max_acceleration_m_s2 = capped(std::clamp(a_max, floor, cap), caps_.acceleration_m_s2);
  out.min_acceleration_m_s2 = -capped(-std::clamp(a_min, -cap, -floor), caps_.acceleration_m_s2);
  out.jerk_m_s3 = jerk_limit_m_s3();
  return out;
}

const ConstrainedTrajectoryGenerator::Output& ConstrainedTrajectoryGenerator::step(double target_m,
                                                                                   double ps,
                                                                                   double pr,
                                                                                   double dt_s) {
  if (std::isfinite(target_m)) output_.target_m = std::clamp(target_m, 0.0, model_->stroke_m());
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return output_;
  const double h = dt_s / params_.substeps;
  for (int i = 0; i < params_.substeps; ++i) {
    // Limits at the velocity reached if the acceleration is removed now at the jerk limit.
    const Demand& s = generator_.state();
    const double settling_velocity = s.velocity_m_s + s.acceleration_m_s2 *
                                                          std::abs(s.acceleration_m_s2) /
                                                          (2.0 * jerk_limit_m_s3());
    output_.limits = limits(settling_velocity, ps, pr);
    const Demand& g = generator_.substep(output_.target_m, output_.limits, h);
    filter_.step(g.position_m, h);
  }
  output_.generator = generator_.state();
  output_.demand = filter_.output();
  return output_;
}

void ConstrainedTrajectoryGenerator::reset(const Demand& state) {
  // The filter starts at the state; the generator where the filter's input must be for the
  // filter to continue smoothly (snap zero): (1 + s/w)^4 y = x, so x = y + 4y'/w + 6y''/w^2 +
  // 4y'''/w^3 and its derivatives (higher terms of y zero). At rest that is the state itself.
  const double w = filter_.pole_rad_s();
  const double v = state.velocity_m_s;
  const double a = state.acceleration_m_s2;
  const double j = state.jerk_m_s3;
  generator_.reset(
      Demand{state.position_m + 4.0 * v / w + 6.0 * a / (w * w) + 4.0 * j / (w * w * w),
             v + 4.0 * a / w + 6.0 * j / (w * w), a + 4.0 * j / w, 0.0});
  filter_.reset(state);
  output_.generator = generator_.state();
  output_.demand = filter_.output();
  output_.target_m = std::clamp(state.position_m, 0.0, model_->stroke_m());
}

}  // namespace isa::control
