// Piston position, velocity and acceleration estimated from the sensor frame alone: the ISA
// has no velocity or acceleration sensor, its encoder is read at 1 kHz (1 um) while the loop
// runs at 10 kHz, and the controller may use only the nominal model (design.md).
//
// Model. Eq. (7), m y'' = F_rod - F_l, with F_rod the load-cell force (hydraulic force minus
// friction, plus any end-stop force) and m_n the nominal mass:
//   y' = v
//   v' = (1 + theta) a_m + d,   a_m = F_rod / m_n    (the model acceleration, read at 10 kHz)
//   d' = w_d                    (random walk, jerk density q_d)
//   theta = m_n / m - 1         (load-mass error, constant: estimated, see below)
// d, the disturbance acceleration, is what a_m does not explain: -F_l / m, and whatever of
// the mass error theta has not (yet) taken up.
//
// Filter (theta held). A steady-state (periodic) Kalman filter on x = [y, v, d]:
//  - every step (period dt, an input): predict with a_m linear over the period (trapezoid:
//    exact for a force ramp) and d held;
//  - only when a new encoder sample arrives (SensorFrame::position_sample_count changed):
//    correct with the innovation z - y(t_s), y(t_s) the estimate extrapolated back to the
//    instant the sample was taken, Params::position_latency_s before the frame (0 for the
//    simulated encoder, whose sample arrives in the frame it was taken in; a link's latency
//    goes here). The held value is never used again, so it cannot drag the estimate back to
//    where the piston was. The correction K nu is carried forward to the frame time by the
//    model's transition matrix: exact for this linear model, and it leaves the error
//    dynamics' eigenvalues those of the undelayed filter.
//  - K is computed once, at construction, by iterating the discrete Riccati equation of the
//    lifted 1 kHz system (N = position_sample_period / period predictions with 10 kHz process
//    noise, then one measurement), so step() is a few dozen flops, deterministic and
//    allocation-free. Measurement noise: resolution^2/12 (quantisation) plus
//    position_noise_std^2. Process noise: the force channel's noise on a_m, and q_d on d.
//    Defaults: K = [0.617, 290.5 1/s, 67786 1/s^2], error poles at 76 Hz (zeta 0.5 pair, one
//    real): w_c ~ (q_d / (R T))^(1/6).
//  - Output acceleration = (1 + theta) a_m + d: the current force reading, no filter lag.
//
// How it copes with a wrong mass. A load r times the nominal makes a_m r times the true
// acceleration (the load cell reads m y''). Two mechanisms share the error:
//  - d alone (the filter is a complementary blend: a_m at high frequency, the encoder at low)
//    leaves the error (1/r - 1) y'' times a high-pass H(s) ~ (s/w_c)^3 (three integrators
//    between d and the measured position): small for slow motion, nearly all of it in the
//    first milliseconds of a step. Measured, raw 4 mm step at 2x / 0.5x: 77 / 112 mm/s peak
//    velocity error.
//  - theta, by recursive least squares with forgetting (memory mass_adaptation_memory_s) on
//    the innovations, regressed on their sensitivity to theta: a second, fixed-gain copy of
//    the filter driven by a_m (3 more states, same K). A constant force has no sensitivity
//    once d has absorbed it, so constant forces go to d and accelerations to theta. theta is
//    clamped to the range of mass_ratio_min..max, and a sample is used only with enough
//    excitation (mass_adaptation_excitation_sigma, _min_sensitivity_stds). Measured: the mass
//    ratio is learned to 0.1% within one 4 mm step (2x, 0.5x); peak velocity error 2.8 /
//    13 mm/s during that first step, 0.4 / 0.3 mm/s on the next.
//  - events that no mass explains pause theta (2 x mass_adaptation_hold_s) while d takes them:
//    an innovation beyond what any allowed mass explains (a force step on the load, a
//    contact), a saturated force (or pressure) reading, the estimate meeting an end stop.
//    Measured: a 1 kN step force leaves the mass estimate at 1.000 and d at -F/m to 0.3%.
//
// End stops. The estimate is projected onto [0, stroke]: a piston cannot pass a stop, so an
// estimate that reaches one stops there. An impact at speed lasts ~0.5 ms at ~2000 m/s^2 and
// saturates the load cell, so neither it nor the rebound is seen; measured at 0.42 m/s into
// the stop, the velocity error is below 5 mm/s again 7 ms after contact.
//
// Which force: ForceSource::kLoadCell (default) or kChamberPressures (a_m from P1 A1 - P2 A2).
// The load cell measures m y'' + F_l directly. The pressures add the friction (sigma v plus
// 40..60 N Coulomb/Stribeck that flips with v: 0.5..1 m/s^2 at 77 kg, which d follows only at
// its bandwidth) and the end-stop reaction (kN while the piston stands still), and they read
// clipped above 200 bar, for a noise (2.3 N equivalent) hardly below the load cell's (3.1 N).
// Measured in closed loop with the Table 4 sensors and noise (test StateEstimatorForceSource):
// load cell / pressures, 4 mm step 0.21 / 0.55 mm/s and 0.26 / 0.58 m/s^2 RMS error; 1 mm
// 10 Hz sine 0.12 / 0.72 mm/s and 0.05 / 0.37 m/s^2.
//
// Series compliance (test rig, Sec. 6; the nominal model knows nothing of it). The load cell
// then reads the spring force, the load's acceleration times its mass, while the encoder reads
// the 0.3 kg piston, which leads the load by F/k (up to ~1.5 mm at 4.65 kN/mm) and rings
// against it. Bounded, not accurate: measured 209 mm/s peak / 20 mm/s RMS velocity error on a
// raw 4 mm step, right again at rest. At the rig mode the piston moves only 1 - k_series/k
// (~27%) of what F/m predicts, so the mass estimate reads an apparent 3..5x: with a compliant
// mount, set mass_adaptation_enabled = false.
//
// RT-safety: step(), reset() and reset_mass_estimate() are RT-safe (no allocation, no
// exceptions, no clocks); the constructor and Params::validate() are not (they throw
// config::ConfigError).
#pragma once

#include <cstdint>

#include "isa/config/field_visitor.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::control {

struct StateEstimate {
  double position_m = 0.0;
  double velocity_m_s = 0.0;
  double acceleration_m_s2 = 0.0;
};

class StateEstimator {
 public:
  // Where the model acceleration a_m comes from (stable numbers: configuration files).
  enum class ForceSource : int {
    kLoadCell = 0,          // SensorFrame::force_N
    kChamberPressures = 1,  // P1 A1 - P2 A2, nominal areas
  };

  struct Params {
    ForceSource force_source = ForceSource::kLoadCell;
    // Loop period the gains are computed for; step() takes the actual period.
    double period_s = 100e-6;
    // Encoder (Table 4): 1 kHz, 1 um.
    double position_sample_period_s = 1e-3;
    double position_resolution_m = 1e-6;
    double position_noise_std_m = 0.0;  // beyond quantisation
    // Age of an encoder sample in the frame where it first appears.
    double position_latency_s = 0.0;
    // Load cell: 3 N noise and a 3 N quantum (12 bit over 12.26 kN): sqrt(9 + 9/12).
    double force_noise_std_N = 3.12;
    // One chamber pressure channel: 5 kPa noise and a 4.9 kPa quantum (12 bit over 200 bar).
    double pressure_noise_std_Pa = 5.2e3;
    // Random-walk density of the disturbance acceleration d [m/s^3/sqrt(Hz)]: sets the
    // filter's bandwidth (see above); higher follows a mass error faster, with more noise.
    double disturbance_jerk_density_m_s3_rt_Hz = 1.0;
    // step() rejects a period outside (0, max_period_s] (counted, estimate held).
    double max_period_s = 5e-3;
    // Online load-mass estimate (see above): on/off, the allowed range of m / m_n, and the
    // memory of the recursive least squares [s] (older excitation is forgotten).
    bool mass_adaptation_enabled = true;
    double mass_ratio_min = 0.2;
    double mass_ratio_max = 5.0;
    double mass_adaptation_memory_s = 5.0;
    // Innovation std assumed by the mass estimate on top of the filter's own (unmodelled
    // dynamics, e.g. a compliant mount): larger adapts more cautiously.
    double mass_adaptation_model_error_m = 1e-6;
    // A sample updates the mass estimate only if its sensitivity to the mass exceeds both
    // excitation_sigma standard deviations of what the force noise alone produces at rest
    // (below it the regressor is noise, which biases least squares towards an infinite mass)
    // and min_sensitivity_stds innovation stds (so one sample carries real information, not
    // a drift of the encoder's quantisation error, which at low speed is far from white).
    double mass_adaptation_excitation_sigma = 20.0;
    double mass_adaptation_min_sensitivity_stds = 2.0;
    // A sample that no mass in [mass_ratio_min, mass_ratio_max] explains to within this many
    // innovation stds (a force step on the load, an impact), a saturated force or pressure
    // reading, or the estimate meeting an end stop, pauses the mass estimate for 2 hold_s: the
    // disturbance state absorbs the event first, so it is not mistaken for a mass; then the
    // sensitivity to the mass restarts and settles before it is regressed on again.
    double mass_adaptation_innovation_sigma = 5.0;
    double mass_adaptation_hold_s = 0.02;

    // Describes the fields with their ranges (YAML loading and validation share it);
    // force_source as an integer (0 load cell, 1 chamber pressures).
    void describe(config::FieldVisitor& visitor);
    // Throws config::ConfigError naming each bad field, its value and the allowed range.
    void validate() const;
  };

  // Results of one step: zero and positive are normal, negative are rejected inputs.
  enum class Status : int {
    kPredicted = 0,         // predicted only (no new encoder sample)
    kCorrected = 1,         // predicted and corrected with a new encoder sample
    kInitialised = 2,       // first frame (or after reset): estimate at rest at the reading
    kInvalidPeriod = -1,    // dt not in (0, max_period_s]: estimate held
    kInvalidForce = -2,     // force or pressure not finite: last finite value used
    kInvalidPosition = -3,  // encoder reading not finite: correction skipped
    kDiverged = -4,         // the state went non-finite: re-initialised from the frame
  };

  // Filter state at the time of the last frame, with what telemetry logs.
  struct State {
    double position_m = 0.0;
    double velocity_m_s = 0.0;
    double disturbance_acceleration_m_s2 = 0.0;  // d
    double model_acceleration_m_s2 = 0.0;        // a_m of the last frame
    double inverse_mass_gain = 0.0;              // theta = m_n / m - 1: a = (1 + theta) a_m + d
    double inverse_mass_gain_variance = 0.0;     // RLS covariance of theta
    double sensitivity_position_m = 0.0;         // d y / d theta
    double sensitivity_velocity_m_s = 0.0;       // d v / d theta
    double sensitivity_disturbance_m_s2 = 0.0;   // d d / d theta
    std::uint32_t position_sample_count = 0;     // of the last encoder sample used
    bool initialised = false;
    double mass_adaptation_hold_s = 0.0;  // remaining pause of the mass estimate
    bool at_end_stop = false;             // the estimate was projected onto a stop this step
    std::uint64_t rejected_count = 0;     // steps with a negative status
  };

  // Last step's outputs and intermediates.
  struct Output {
    StateEstimate estimate;
    double mass_ratio = 1.0;  // estimated m / m_n (1 without mass adaptation)
    double model_acceleration_m_s2 = 0.0;
    double disturbance_acceleration_m_s2 = 0.0;
    double innovation_m = 0.0;  // of this step's correction, 0 without one
    Status status = Status::kInitialised;
  };

  // Steady-state correction gains, applied per encoder sample.
  struct Gains {
    double position = 0.0;          // [1]
    double velocity_1_s = 0.0;      // [1/s]
    double disturbance_1_s2 = 0.0;  // [1/s^2]
  };

  // Not RT-safe. Throws config::ConfigError on bad params or a bad nominal mass/area.
  StateEstimator(const NominalModel& model, const Params& params);

  // RT-safe. One loop period: the frame just read and the time since the previous one.
  StateEstimate step(const plant::SensorFrame& frame, double dt_s);
  // RT-safe. Restarts at rest at the frame's position (d cancels the force reading, so a
  // piston held against a load starts with zero acceleration). The load-mass estimate
  // survives it (the load has not changed); see reset_mass_estimate().
  void reset(const plant::SensorFrame& frame);
  // RT-safe. Forgets the load-mass estimate (back to the nominal mass, full uncertainty), e.g.
  // after the load was changed.
  void reset_mass_estimate();

  const StateEstimate& estimate() const { return output_.estimate; }
  const Output& output() const { return output_; }
  const State& state() const { return state_; }
  const Gains& gains() const { return gains_; }
  const Params& params() const { return params_; }
  // Sensitivity a sample needs to update the mass estimate [m] (the larger of the two gates).
  double mass_adaptation_threshold_m() const { return min_sensitivity_m_; }

 private:
  // Initial (and largest) RLS variance of theta: a prior std of 1 (theta = 1 is half the
  // nominal mass, theta -> -1 an infinite one).
  static constexpr double kInitialInverseMassGainVariance = 1.0;

  double model_acceleration(const plant::SensorFrame& frame) const;
  double correct(double measured_position_m);  // returns the innovation
  void adapt_mass(double innovation_m, double sensitivity_m);
  void project_onto_stroke();
  void hold_mass_adaptation();
  void publish(Status status, double innovation_m);

  Params params_;
  double mass_kg_;
  double area_1_m2_;
  double area_2_m2_;
  double stroke_m_;
  Gains gains_;
  double innovation_variance_m2_ = 0.0;
  double forgetting_factor_ = 1.0;
  double min_sensitivity_m_ = 0.0;
  double theta_min_ = 0.0;
  double theta_max_ = 0.0;
  State state_;
  Output output_;
};

}  // namespace isa::control
