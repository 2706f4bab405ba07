// Parameter set of the ISA plant model (paper Sec. 2; values and their provenance in
// plant/config/isa-plant.yaml and shared/reference/isa-parameters.md). All SI.
#pragma once

#include <string>

namespace isa::plant {

struct GeometryParams {
  double piston_diameter_m = 21.5e-3;  // Table 1
  double rod_diameter_m = 12e-3;       // Table 1
  double stroke_m = 0.100;             // Table 1
  double dead_volume_1_m3 = 2e-6;      // V01, piston side
  double dead_volume_2_m3 = 2e-6;      // V02, annulus side

  double piston_area_m2() const;   // A1
  double annulus_area_m2() const;  // A2
  // Chamber volumes at piston position y (Eq. 5): V1 = V01 + A1 y, V2 = V02 + A2 (L - y),
  // floored at a tenth of the dead volume (a piston pressed into a stop).
  double volume_1_m3(double y) const;
  double volume_2_m3(double y) const;
};

struct FluidParams {
  double supply_pressure_Pa = 200e5;
  double return_pressure_Pa = 1e5;
  double bulk_modulus_Pa = 1.2e9;  // beta_e
  double density_kg_m3 = 860.0;
  double orifice_coefficient = 0.61;  // C in Eq. (4)
  // Orifice flow is turbulent (sqrt) above this pressure drop and blends into a laminar
  // (linear) law below it, so dQ/dP stays finite at dP = 0.
  double laminar_transition_pressure_Pa = 2e5;
  // Gas release: near the cavitation pressure the oil's effective bulk modulus falls smoothly
  // to zero, beta_eff = beta (1 - exp(-(P - P_cav)/band)), so a chamber pressure approaches
  // the floor without crossing it and the right-hand side stays smooth.
  double cavitation_pressure_Pa = 0.05e5;  // absolute
  double gas_release_band_Pa = 1e5;

  double flow_constant() const;  // kv = C sqrt(2/rho), Eq. (4)
};

struct ReliefValveParams {
  double cracking_pressure_Pa = 220e5;  // Fig. 2
  // Linear override characteristic above cracking: Q = gain * (P - P_crack).
  double flow_gain_m3_s_Pa = 3e-10;
};

// One spool metering land (Eq. 2). Opening x is the spool displacement in the direction that
// opens this land; x <= x_t is the leakage region.
struct LandParams {
  double area_gradient_m2_m = 1.68e-3;      // w1, below the dual-gain breakpoint
  double gain_ratio = 2.5;                  // area gradient beyond x_b relative to w1
  double dual_gain_breakpoint_m = 0.15e-3;  // x_b, 25% of the spool range
  double overlap_m = 0.010e-3;              // x_ol: linear area is zero here
  double leakage_breakpoint_m = 0.020e-3;   // x_t: leakage/linear join
  double saturation_area_m2 = 1.99e-6;      // A_sat, valve-body series orifice (Eq. 2c)
};

struct ServovalveParams {
  double spool_range_m = 0.6e-3;  // Table 4: +/- range; demands are clamped to it
  double natural_frequency_rad_s = 2.0 * 3.14159265358979323846 * 200.0;  // omega_s
  double damping_ratio = 0.7;                                             // zeta_s
  double delay_s = 0.2e-3;       // tau, assumed: gives the paper's lambda limit (see the YAML)
  double rate_limit_m_s = 0.15;  // R_lim
  // Lands named as in Eq. (3): d supply->1, c 1->return, b supply->2, a 2->return.
  LandParams land_a, land_b, land_c, land_d;
};

// Eq. (6) Stribeck friction, F = sigma v + sign(v) (Fc + Fs exp(-|v|/cs)) when sliding, made
// to hold a stationary piston by a stiff presliding (bristle) element.
struct FrictionParams {
  double viscous_N_s_m = 300.0;           // sigma
  double coulomb_N = 40.0;                // Fc
  double static_excess_N = 20.0;          // Fs: breakaway at Fc + Fs
  double stribeck_velocity_m_s = 5e-3;    // cs
  double presliding_stiffness_N_m = 1e8;  // bristle stiffness: 0.6 um deflection at breakaway
  double presliding_damping_ratio = 0.7;  // bristle damping, relative to the piston-side mass
};

struct SeriesComplianceParams {
  bool enabled = false;
  double stiffness_N_m = 4.65e6;  // Sec. 6
  double damping_N_s_m = 1.9e3;
  double piston_mass_kg = 0.3;  // piston + rod, moving on the actuator side of the spring
};

struct LoadParams {
  double mass_kg = 77.0;  // piston + load
  SeriesComplianceParams compliance;
};

struct EndStopParams {
  double stiffness_N_m = 1e9;
  double damping_ratio = 0.7;  // relative to the piston-side mass
};

// One 12-bit (or other) analogue channel: range, resolution in bits, noise.
struct AnalogChannelParams {
  double min = 0.0;
  double max = 1.0;
  int bits = 12;
  double noise_std = 0.0;  // in the channel's unit, before quantisation
};

struct SensorParams {
  // Ideal: every channel at the control rate, no quantisation, no noise, no range limits.
  bool ideal = false;
  bool noise_enabled = false;
  int noise_seed = 1;
  double position_rate_hz = 1000.0;  // absolute encoder
  double position_resolution_m = 1e-6;
  double position_noise_std_m = 0.0;  // added before quantisation
  AnalogChannelParams spool{-0.6e-3, 0.6e-3, 12, 0.3e-6};
  AnalogChannelParams force{-5000.0, 7260.0, 12, 3.0};
  AnalogChannelParams pressure{0.0, 200e5, 12, 5e3};
  AnalogChannelParams motor_current{-20e-3, 20e-3, 12, 10e-6};
};

struct IntegrationParams {
  double control_period_s = 100e-6;
  int substeps = 4;  // RK4 steps per control period
};

struct PlantParams {
  GeometryParams geometry;
  FluidParams fluid;
  ReliefValveParams relief;
  ServovalveParams valve;
  FrictionParams friction;
  LoadParams load;
  EndStopParams end_stops;
  SensorParams sensors;
  IntegrationParams integration;
};

// Default parameter set, identical to plant/config/isa-plant.yaml (a test checks this). The
// retraction lands (b, c) are scaled by the matched-velocity factor of Sec. 2.1.
PlantParams default_plant_params();

// Matched-velocity cut: land area scale of the retraction lands that makes the no-load
// full-spool retraction velocity equal the extension velocity (derived, see the YAML file).
inline constexpr double kRetractionLandScale = 1.2144;

}  // namespace isa::plant
