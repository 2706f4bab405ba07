#include "isa/plant/plant_model.hpp"

#include <algorithm>
#include <cmath>

#include "isa/plant/parameter_file.hpp"

namespace isa::plant {
namespace {

const PlantParams& validated(const PlantParams& params) {
  validate(params);
  return params;
}

// exp(r) for the small r = P/beta of a liquid: a degree-7 Taylor series (relative error below
// 3e-13 for |r| < 0.1) is several times cheaper than std::exp and runs twice per derivative.
double exp_small(double r) {
  if (std::abs(r) >= 0.1) return std::exp(r);
  return 1.0 +
         r * (1.0 +
              r * (1.0 / 2 +
                   r * (1.0 / 6 + r * (1.0 / 24 + r * (1.0 / 120 + r * (1.0 / 720 + r / 5040))))));
}

double piston_side_mass(const LoadParams& load) {
  return load.compliance.enabled ? load.compliance.piston_mass_kg : load.mass_kg;
}

}  // namespace

PlantModel::PlantModel(const PlantParams& params)
    : params_(validated(params)),
      land_a_(params.valve.land_a),
      land_b_(params.valve.land_b),
      land_c_(params.valve.land_c),
      land_d_(params.valve.land_d),
      orifice_(params.fluid.flow_constant(), params.fluid.laminar_transition_pressure_Pa),
      area_1_(params.geometry.piston_area_m2()),
      area_2_(params.geometry.annulus_area_m2()),
      piston_side_mass_(piston_side_mass(params.load)),
      load_side_mass_(params.load.mass_kg -
                      (params.load.compliance.enabled ? piston_side_mass_ : 0.0)),
      friction_(params.friction, piston_side_mass_),
      end_stop_damping_N_s_m_(2.0 * params.end_stops.damping_ratio *
                              std::sqrt(params.end_stops.stiffness_N_m * piston_side_mass_)) {}

double PlantModel::bulk_modulus_factor(double pressure_Pa, double net_inflow_m3_s) const {
  // 1 - exp(-u): proportional to the distance from the floor near it, so a draining chamber
  // approaches the floor exponentially and never crosses it; 1 to 2e-16 from 36 bands up.
  // Filling, the factor is at least kMinGasStiffness, so a chamber sitting on the floor (a
  // solver may land exactly there) rises again as soon as oil flows in. Both branches vanish
  // with the flow, so dP/dt stays continuous.
  const FluidParams& f = params_.fluid;
  const double u = (pressure_Pa - f.cavitation_pressure_Pa) / f.gas_release_band_Pa;
  const double factor = u >= 36.0 ? 1.0 : (u <= 0.0 ? 0.0 : -std::expm1(-u));
  return net_inflow_m3_s > 0.0 ? std::max(factor, kMinGasStiffness) : factor;
}

double PlantModel::oil_density_ratio(double pressure_Pa) const {
  // rho(P)/rho0 = exp(integral dP / beta_eff(P)) = exp(P/beta) (1 - exp(-u))^(band/beta),
  // normalised to the liquid's exp(P/beta) far above the band.
  const FluidParams& f = params_.fluid;
  const double beta = f.bulk_modulus_Pa;
  const double u = (pressure_Pa - f.cavitation_pressure_Pa) / f.gas_release_band_Pa;
  if (u >= 36.0) return exp_small(pressure_Pa / beta);
  if (u <= 0.0) return 0.0;
  return std::exp(pressure_Pa / beta + f.gas_release_band_Pa / beta * std::log(-std::expm1(-u)));
}

double PlantModel::end_stop_force_N(double y, double v) const {
  const double k = params_.end_stops.stiffness_N_m;
  // The contact damping ramps in over the first kEndStopDampingRamp_m of penetration, so the
  // force is continuous at contact (a step in it costs any fixed-step integrator accuracy).
  // A stop pushes, never pulls: the force is clipped at zero on rebound.
  const auto contact = [&](double penetration, double closing_speed) {
    const double c = end_stop_damping_N_s_m_ * std::min(penetration / kEndStopDampingRamp_m, 1.0);
    return std::max(0.0, k * penetration + c * closing_speed);
  };
  if (y < 0.0) return contact(-y, -v);
  const double over = y - params_.geometry.stroke_m;
  if (over > 0.0) return -contact(over, v);
  return 0.0;
}

StateVector PlantModel::derivatives(const StateVector& x, const PlantInputs& u,
                                    PlantSignals* signals) const {
  const FluidParams& fluid = params_.fluid;
  const ServovalveParams& valve = params_.valve;
  const double y = x[kPistonPosition];
  const double v = x[kPistonVelocity];
  const double p1 = x[kChamberPressure1];
  const double p2 = x[kChamberPressure2];
  const double xs = x[kSpoolPosition];
  const double vs = x[kSpoolVelocity];
  StateVector dx;

  // Eq. (1): second-order spool dynamics, spool velocity saturated at R_lim.
  const double wn = valve.natural_frequency_rad_s;
  double spool_acc = wn * wn * (u.spool_demand_m - xs) - 2.0 * valve.damping_ratio * wn * vs;
  if ((vs >= valve.rate_limit_m_s && spool_acc > 0.0) ||
      (vs <= -valve.rate_limit_m_s && spool_acc < 0.0)) {
    spool_acc = 0.0;
  }

  // Eq. (2)-(4): positive spool opens d (supply->1) and a (2->return).
  const double ps = u.supply_pressure_Pa;
  const double pr = fluid.return_pressure_Pa;
  const double q1 = orifice_.flow_m3_s(land_d_.area_m2(xs), ps - p1) -
                    orifice_.flow_m3_s(land_c_.area_m2(-xs), p1 - pr);
  const double q2 = orifice_.flow_m3_s(land_b_.area_m2(-xs), ps - p2) -
                    orifice_.flow_m3_s(land_a_.area_m2(xs), p2 - pr);
  const double crack = params_.relief.cracking_pressure_Pa;
  const double relief1 = p1 > crack ? params_.relief.flow_gain_m3_s_Pa * (p1 - crack) : 0.0;
  const double relief2 = p2 > crack ? params_.relief.flow_gain_m3_s_Pa * (p2 - crack) : 0.0;

  // Eq. (5): chamber continuity.
  const double v1 = params_.geometry.volume_1_m3(y);
  const double v2 = params_.geometry.volume_2_m3(y);
  const double beta = fluid.bulk_modulus_Pa;
  const double inflow1 = q1 - relief1;
  const double inflow2 = q2 - relief2;
  const double net1 = inflow1 - area_1_ * v;  // volume rate into chamber 1 net of its growth
  const double net2 = inflow2 + area_2_ * v;
  const double dp1 = beta * bulk_modulus_factor(p1, net1) / v1 * net1;
  const double dp2 = beta * bulk_modulus_factor(p2, net2) / v2 * net2;

  // Eq. (6)-(7).
  const Friction::Result friction = friction_.evaluate(v, x[kFrictionDeflection]);
  const double hydraulic = p1 * area_1_ - p2 * area_2_;
  const double stop = end_stop_force_N(y, v);
  double rod_force = 0.0;
  double piston_acc = 0.0;
  double load_acc = 0.0;
  if (params_.load.compliance.enabled) {
    const SeriesComplianceParams& c = params_.load.compliance;
    rod_force = c.stiffness_N_m * (y - x[kLoadPosition]) + c.damping_N_s_m * (v - x[kLoadVelocity]);
    piston_acc = (hydraulic - friction.force_N + stop - rod_force) / piston_side_mass_;
    load_acc = (rod_force - u.external_force_N) / load_side_mass_;
    dx[kLoadPosition] = x[kLoadVelocity];
  } else {
    piston_acc = (hydraulic - friction.force_N + stop - u.external_force_N) / piston_side_mass_;
    load_acc = piston_acc;
    rod_force = hydraulic - friction.force_N + stop;
    dx[kLoadPosition] = v;
  }

  dx[kPistonPosition] = v;
  dx[kPistonVelocity] = piston_acc;
  dx[kLoadVelocity] = load_acc;
  dx[kChamberPressure1] = dp1;
  dx[kChamberPressure2] = dp2;
  dx[kSpoolPosition] = vs;
  dx[kSpoolVelocity] = spool_acc;
  dx[kFrictionDeflection] = friction.deflection_rate_m_s;
  dx[kOilDelivered1] = oil_density_ratio(p1) * inflow1;
  dx[kOilDelivered2] = oil_density_ratio(p2) * inflow2;

  if (signals != nullptr) {
    *signals = PlantSignals{v1,      v2,        q1,         q2,
                            relief1, relief2,   hydraulic,  friction.force_N,
                            stop,    rod_force, piston_acc, load_acc};
  }
  return dx;
}

void PlantModel::project(StateVector& x) const {
  const double bound = friction_.max_deflection_m();
  x[kFrictionDeflection] = std::clamp(x[kFrictionDeflection], -bound, bound);
  const double rate = params_.valve.rate_limit_m_s;
  x[kSpoolVelocity] = std::clamp(x[kSpoolVelocity], -rate, rate);
  const double floor = params_.fluid.cavitation_pressure_Pa;
  x[kChamberPressure1] = std::max(x[kChamberPressure1], floor);
  x[kChamberPressure2] = std::max(x[kChamberPressure2], floor);
}

double PlantModel::leakage_equilibrium_pressure_Pa(int chamber) const {
  const SpoolLand& in = chamber == 1 ? land_d_ : land_b_;
  const SpoolLand& out = chamber == 1 ? land_c_ : land_a_;
  const double ps = params_.fluid.supply_pressure_Pa;
  const double pr = params_.fluid.return_pressure_Pa;
  double lo = pr;
  double hi = ps;
  for (int i = 0; i < 200; ++i) {  // bisection: net inflow decreases with pressure
    const double p = 0.5 * (lo + hi);
    const double net =
        orifice_.flow_m3_s(in.area_m2(0.0), ps - p) - orifice_.flow_m3_s(out.area_m2(0.0), p - pr);
    (net > 0.0 ? lo : hi) = p;
  }
  return 0.5 * (lo + hi);
}

StateVector PlantModel::rest_state(double position_m) const {
  StateVector x = StateVector::Zero();
  x[kPistonPosition] = position_m;
  x[kLoadPosition] = position_m;
  x[kChamberPressure1] = leakage_equilibrium_pressure_Pa(1);
  x[kChamberPressure2] = leakage_equilibrium_pressure_Pa(2);
  return x;
}

}  // namespace isa::plant
