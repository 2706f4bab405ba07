// The ISA plant's equations: servovalve (Eq. 1), lands and orifices (Eq. 2-4), chambers
// (Eq. 5), friction (Eq. 6), piston and load (Eq. 7), i.e. the full model of Eq. (8), plus
// what the paper leaves implicit: 220 bar chamber relief valves (Fig. 2), gas release and a
// cavitation floor (the bulk modulus falls smoothly to zero in a band above the floor),
// stiff damped end stops at 0 and the stroke, and an optional series compliance between
// piston and load (the test rig of Sec. 6).
//
// This is the continuous-time right-hand side only; SimulatedPlant integrates it. The same
// function is what the CVODE reference test integrates. RT-safe: derivatives() allocates
// nothing.
#pragma once

#include <Eigen/Core>

#include "isa/plant/friction.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/spool_land.hpp"

namespace isa::plant {

enum StateIndex : int {
  kPistonPosition,  // y [m], 0 = fully retracted
  kPistonVelocity,  // dy/dt [m/s]
  kLoadPosition,    // equals the piston's without series compliance
  kLoadVelocity,
  kChamberPressure1,    // P1, piston side [Pa, absolute]
  kChamberPressure2,    // P2, annulus side
  kSpoolPosition,       // x_s [m]
  kSpoolVelocity,       // dx_s/dt
  kFrictionDeflection,  // presliding element z [m]
  kOilDelivered1,       // integral of rho(P1)/rho0 * net inflow of chamber 1 [m^3], for
  kOilDelivered2,       //   the volume balance: equals the change of V1 rho(P1)/rho0
  kStateSize
};
using StateVector = Eigen::Matrix<double, kStateSize, 1>;

// Inputs held constant over one integration step.
struct PlantInputs {
  double spool_demand_m = 0.0;    // x_sd after the valve's transport delay
  double external_force_N = 0.0;  // F_l of Eq. (7), on the load; positive opposes extension
  double supply_pressure_Pa = 0.0;
};

// Everything the derivatives are computed from, for sensors, tests and tools.
struct PlantSignals {
  double chamber_volume_1_m3 = 0.0;
  double chamber_volume_2_m3 = 0.0;
  double valve_flow_1_m3_s = 0.0;   // net valve flow into chamber 1, Q1 of Eq. (3)
  double valve_flow_2_m3_s = 0.0;   // net valve flow into chamber 2 (-Q2 of Eq. 3's sign)
  double relief_flow_1_m3_s = 0.0;  // out of chamber 1 to return
  double relief_flow_2_m3_s = 0.0;
  double hydraulic_force_N = 0.0;  // P1 A1 - P2 A2
  double friction_force_N = 0.0;
  double end_stop_force_N = 0.0;  // on the piston, positive extends
  double rod_force_N = 0.0;       // what the load cell measures, positive pushes the load
  double piston_acceleration_m_s2 = 0.0;
  double load_acceleration_m_s2 = 0.0;
};

class PlantModel {
 public:
  // Throws config::ConfigError if the parameters are invalid. Not RT-safe.
  explicit PlantModel(const PlantParams& params);

  // dx/dt at x for inputs u; fills `signals` if given. RT-safe.
  StateVector derivatives(const StateVector& x, const PlantInputs& u,
                          PlantSignals* signals = nullptr) const;
  // Enforces the state's hard constraints after an integration step: presliding deflection
  // within its bound, spool velocity within the rate limit, pressures not below the
  // cavitation floor (which the gas-release model only approaches).
  void project(StateVector& x) const;

  // At rest at `position_m`, spool centred, chamber pressures at the leakage equilibrium.
  StateVector rest_state(double position_m) const;
  // Chamber pressure where supply leakage in and return leakage out balance (spool centred,
  // piston still), for chamber 1 and 2.
  double leakage_equilibrium_pressure_Pa(int chamber) const;

  const PlantParams& params() const { return params_; }
  const SpoolLand& land_a() const { return land_a_; }
  const SpoolLand& land_b() const { return land_b_; }
  const SpoolLand& land_c() const { return land_c_; }
  const SpoolLand& land_d() const { return land_d_; }
  const Orifice& orifice() const { return orifice_; }
  const Friction& friction() const { return friction_; }
  double piston_area_m2() const { return area_1_; }
  double annulus_area_m2() const { return area_2_; }
  // Mass on the actuator side: the whole mass, or the piston alone with series compliance.
  double piston_side_mass_kg() const { return piston_side_mass_; }

  // beta_eff / beta at a chamber pressure, given the net volume rate into the chamber: 1 above
  // the gas-release band, smoothly to 0 at the cavitation floor while draining.
  double bulk_modulus_factor(double pressure_Pa, double net_inflow_m3_s) const;
  // Oil density relative to zero pressure, rho(P)/rho0 = exp(integral dP / beta_eff): the
  // weight that makes d/dt [V rho] = rho Q_in exact (Eq. 5 conserves oil mass) everywhere but
  // within kMinGasStiffness bands of the floor.
  double oil_density_ratio(double pressure_Pa) const;

  static constexpr double kEndStopDampingRamp_m = 10e-6;
  static constexpr double kMinGasStiffness = 1e-3;

 private:
  double end_stop_force_N(double y, double v) const;

  PlantParams params_;
  SpoolLand land_a_, land_b_, land_c_, land_d_;
  Orifice orifice_;
  double area_1_, area_2_;
  double piston_side_mass_, load_side_mass_;
  Friction friction_;
  double end_stop_damping_N_s_m_;
};

}  // namespace isa::plant
