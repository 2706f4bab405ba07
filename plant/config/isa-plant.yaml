# ISA plant parameters (paper: Wilson, Plummer, Georgilas, Actuators 2025, 14, 435, Sec. 2).
# All SI. Every value is marked:
#   [paper]   stated in the paper
#   [derived] computed from paper values (derivation given)
#   [assumed] engineering estimate; re-identify these on a real ISA
# Every key is required; unknown keys are errors. See shared/reference/isa-parameters.md.

geometry:
  piston_diameter_m: 21.5e-3    # [paper] Table 1 -> A1 = 363.05e-6 m^2 [derived]
  rod_diameter_m: 12.0e-3       # [paper] Table 1 -> A2 = 249.95e-6 m^2 [derived]
  stroke_m: 0.100               # [paper] Table 1
  dead_volume_1_m3: 2.0e-6      # [assumed] V01: V1 = V01 + A1 y (Eq. 5)
  dead_volume_2_m3: 2.0e-6      # [assumed] V02: V2 = V02 + A2 (L - y)

fluid:
  supply_pressure_Pa: 200.0e5   # [paper] Ps
  return_pressure_Pa: 1.0e5     # [assumed] Pr
  bulk_modulus_Pa: 1.2e9        # [assumed] beta_e (studies use 50% and 150%)
  density_kg_m3: 860.0          # [assumed] mineral oil
  orifice_coefficient: 0.61     # [assumed] C; kv = C sqrt(2/rho) = 0.0294 [derived]
  laminar_transition_pressure_Pa: 2.0e5  # [assumed] orifice law blends to laminar below 2 bar
  cavitation_pressure_Pa: 0.05e5         # [assumed] chamber pressure floor (absolute)
  gas_release_band_Pa: 1.0e5             # [assumed] beta_eff = beta (1 - exp(-(P - P_cav)/band))

relief:
  cracking_pressure_Pa: 220.0e5  # [paper] Fig. 2 chamber relief valves
  flow_gain_m3_s_Pa: 3.0e-10     # [assumed] 10 L/min at 5.6 bar above cracking

valve:
  spool_range_m: 0.6e-3                 # [paper] Table 4, +/-
  natural_frequency_rad_s: 1256.6370614359173  # [assumed] 2 pi 200 Hz; puts the SMC lambda limit at 50-55 Hz
  damping_ratio: 0.7                    # [assumed]
  # delay_s [assumed]: a value chosen so that the paper's own piecewise inversion of b-hat
  # (Eq. 36, six regions) reproduces its lambda stability limit of 50-55 Hz (Sec. 4.1, Fig. 7)
  # with the Table 4 sensors and the state estimator: the study finds 54.5 Hz, and lambda =
  # 45 Hz steps with ~1% overshoot (tests/control/sliding_mode_closed_loop_test.cpp). It is
  # not a measurement and not a correction for a sample delay: the command computed at t_k
  # acts from t_k + delay_s here exactly as in a model with the 0.3 ms of isa-parameters.md.
  # With 0.3 ms the lambda limit falls to ~49.4 Hz, below the paper's range, with the
  # piecewise inversion and with an exact inversion of the same b-hat model alike (~49.7 Hz):
  # the limit is the delay's. What the piecewise inversion costs at 0.3 ms is the 45 Hz step:
  # 58 ms settling and 3.9% overshoot against 34 ms and 1.0% with the exact inversion. The
  # study report (tools/sim/report/report.md) shows both delays with both inversions.
  delay_s: 0.2e-3
  rate_limit_m_s: 0.15                  # [assumed] R_lim, half stroke in 4 ms
  # Lands (Eq. 2-3): d supply->chamber 1 and a chamber 2->return open with positive spool
  # (extension); b supply->chamber 2 and c chamber 1->return open with negative spool.
  # w1 [derived]: the linear area alone passes 7 L/min [paper] at full spool with 35 bar per
  #   edge: 1.68e-3 m^2/m (2.125 mm^2 at 0.6 mm). With the series body orifice: 4.80 L/min.
  # saturation_area_m2 [derived]: no-load full-spool extension at 450 mm/s [paper].
  # Lands b and c are scaled by 1.2144 [derived] so that no-load full-spool retraction also
  #   reaches 450 mm/s (the ISA's matched-velocity cut, Sec. 2.1); equal lands give 372 mm/s.
  # dual_gain_breakpoint_m, gain_ratio [paper]: 2.5x gradient beyond 25% spool.
  # overlap_m, leakage_breakpoint_m [assumed]: k = 1/(x_t - x_ol) = 1e5 1/m.
  land_a:
    area_gradient_m2_m: 1.68e-3
    gain_ratio: 2.5
    dual_gain_breakpoint_m: 0.15e-3
    overlap_m: 0.010e-3
    leakage_breakpoint_m: 0.020e-3
    saturation_area_m2: 1.99e-6
  land_b:
    area_gradient_m2_m: 2.040192e-3     # 1.2144 x 1.68e-3
    gain_ratio: 2.5
    dual_gain_breakpoint_m: 0.15e-3
    overlap_m: 0.010e-3
    leakage_breakpoint_m: 0.020e-3
    saturation_area_m2: 2.416656e-6     # 1.2144 x 1.99e-6
  land_c:
    area_gradient_m2_m: 2.040192e-3
    gain_ratio: 2.5
    dual_gain_breakpoint_m: 0.15e-3
    overlap_m: 0.010e-3
    leakage_breakpoint_m: 0.020e-3
    saturation_area_m2: 2.416656e-6
  land_d:
    area_gradient_m2_m: 1.68e-3
    gain_ratio: 2.5
    dual_gain_breakpoint_m: 0.15e-3
    overlap_m: 0.010e-3
    leakage_breakpoint_m: 0.020e-3
    saturation_area_m2: 1.99e-6

friction:                          # Eq. (6)
  viscous_N_s_m: 300.0             # [assumed] sigma
  coulomb_N: 40.0                  # [assumed] Fc
  static_excess_N: 20.0            # [assumed] Fs: breakaway at Fc + Fs = 60 N
  stribeck_velocity_m_s: 5.0e-3    # [assumed] cs
  presliding_stiffness_N_m: 1.0e8  # [assumed] holds a still piston: 0.6 um at breakaway
  presliding_damping_ratio: 0.7    # [assumed] of the presliding element with the moving mass

load:
  mass_kg: 77.0                    # [paper] piston + load (Sec. 5); studies span 31-285 kg
  compliance:                      # series spring between piston and load (test rig, Sec. 6)
    enabled: false
    stiffness_N_m: 4.65e6          # [paper] Sec. 6
    damping_N_s_m: 1.9e3           # [assumed] zeta ~ 0.05
    piston_mass_kg: 0.3            # [assumed] piston + rod, actuator side of the spring

end_stops:                         # at 0 and stroke_m
  stiffness_N_m: 1.0e9             # [assumed] stiff: 7.3 um under the 7.26 kN stall force
  damping_ratio: 0.7               # [assumed] with the piston-side mass

sensors:                           # Table 4
  ideal: false                     # true: exact values every period, no range/resolution
  noise_enabled: false
  noise_seed: 1
  position_rate_hz: 1000.0         # [paper] absolute encoder
  position_resolution_m: 1.0e-6    # [paper]
  position_noise_std_m: 0.0        # [assumed] an absolute encoder is exact to its count
  spool:
    min: -0.6e-3                   # [paper]
    max: 0.6e-3
    bits: 12                       # [paper]
    noise_std: 0.3e-6              # [assumed] ~1 LSB
  force:
    min: -5000.0                   # [paper]
    max: 7260.0
    bits: 12
    noise_std: 3.0                 # [assumed] ~1 LSB
  pressure:                        # Ps, Pr, P1, P2
    min: 0.0                       # [paper]
    max: 200.0e5
    bits: 12
    noise_std: 5.0e3               # [assumed] ~1 LSB (0.05 bar)
  motor_current:
    min: -20.0e-3                  # [paper]
    max: 20.0e-3
    bits: 12
    noise_std: 10.0e-6             # [assumed] ~1 LSB

integration:
  control_period_s: 100.0e-6       # [paper] 10 kHz loops
  substeps: 4                      # RK4 steps per period (see plant/include/isa/plant/rk4.hpp)
