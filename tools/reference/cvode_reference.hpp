// CVODE reference solution of the ISA plant, for the accuracy test and isa-bench. Not RT-safe.
//
// CvodeReference integrates the same PlantModel::derivatives() as SimulatedPlant, with the
// same valve command semantics: a command applied before advance() is clamped like
// SimulatedPlant::apply_valve_command() and passed through the same isa::plant::TransportDelay,
// so every sub-step interval sees exactly the delayed input SimulatedPlant's RK4 sub-step sees.
// CVODE (BDF, Newton, dense direct linear solver, difference-quotient Jacobian) runs interval by
// interval with a stop time at each interval end and is re-initialised (CVodeReInit) wherever
// the input changes, so no step straddles an input discontinuity and no history of the old
// input is carried across it. The model's state-dependent switches (spool rate limit,
// presliding bound, end-stop contact) are located with CVODE's root finder and restarted
// from too (discontinuity locking, see cvode_reference.cpp). PlantModel::project() is not
// applied; state_constraint_violation() checks that the solution respects the bounds.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "isa/plant/parameters.hpp"
#include "isa/plant/plant_model.hpp"

namespace isa::reference {

// Per-component magnitude below which relative accuracy stops mattering: CVODE's absolute
// tolerance is atol_i = rtol * scale_i, so one rtol sets the accuracy of the whole state and
// a loose rtol loosens atol with it. At rtol = 1e-10: 1e-12 m positions, 1e-10 m/s
// velocities, 1e-3 Pa pressures, 1e-14 m spool, 1e-17 m presliding deflection.
plant::StateVector default_state_scale();

struct CvodeStats {
  long steps = 0;
  long rhs_evals = 0;  // including the difference-quotient Jacobian's
  long jacobian_evals = 0;
  long error_test_fails = 0;
  long nonlinear_conv_fails = 0;
  long reinits = 0;  // at input changes and constraint events
  long events = 0;   // constraint mode changes (bound reached or released, contact made or lost)
};

class CvodeReference {
 public:
  // Starts like SimulatedPlant(params, initial_position_m): at rest (rest_state), supply
  // pressure from the parameters, no external force, delay line filled with valve null.
  // `params.integration.substeps` only sets the TransportDelay's sub-step grid (where the
  // delayed input may change), as in SimulatedPlant. Throws std::runtime_error on a CVODE
  // setup failure and config::ConfigError on invalid parameters.
  CvodeReference(const plant::PlantParams& params, double rtol, double initial_position_m = -1.0,
                 const plant::StateVector& state_scale = default_state_scale());
  ~CvodeReference();
  CvodeReference(const CvodeReference&) = delete;
  CvodeReference& operator=(const CvodeReference&) = delete;

  void apply_valve_command(double spool_demand_m);
  // Integrates one control period; throws std::runtime_error if CVODE fails.
  void advance();

  void set_external_force(double force_N);
  void set_supply_pressure(double pressure_Pa);
  const plant::StateVector& state() const;
  double time_s() const;
  std::uint64_t period_count() const;
  const plant::PlantModel& model() const;
  double rtol() const;
  CvodeStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// How far `x` lies outside the constraints PlantModel::project() enforces, each relative to
// its bound (0 inside): spool velocity beyond the rate limit, presliding deflection beyond
// its bound, chamber pressure below the cavitation floor (relative to the floor).
double state_constraint_violation(const plant::PlantModel& model, const plant::StateVector& x);

// --- the aggressive open-loop scenario shared by the accuracy test and isa-bench ---

// Spool demands, one per control period, for `duration_s` of aggressive open-loop motion from
// mid-stroke: full-range (+/- spool_range) steps of alternating sign held 5..20 ms each, with
// a 40 Hz full-amplitude sine over 0.30..0.40 s. The hold times are seeded and steered by a
// SimulatedPlant run on `params` so that the piston roams over the stroke but stays off the
// end stops (the accuracy test checks the travel of the reference solution). Deterministic for
// a seed and parameter set on every platform.
std::vector<double> aggressive_spool_demands(const plant::PlantParams& params,
                                             std::uint64_t seed = 1, double duration_s = 0.5);

// True state after each control period, driven by `demands` from SimulatedPlant's start state
// (mid-stroke unless `initial_position_m` >= 0).
std::vector<plant::StateVector> simulate_rk4(const plant::PlantParams& params,
                                             const std::vector<double>& demands,
                                             double initial_position_m = -1.0);
std::vector<plant::StateVector> simulate_cvode(const plant::PlantParams& params,
                                               const std::vector<double>& demands, double rtol,
                                               double initial_position_m = -1.0,
                                               CvodeStats* stats = nullptr);

// Largest deviation of `trajectory` from `reference` over all control periods.
struct TrajectoryError {
  double position_m = 0.0;  // piston position
  double velocity_m_s = 0.0;
  double pressure_Pa = 0.0;  // either chamber
  double spool_m = 0.0;
  double position_time_s = 0.0;  // when the position error peaked
  double pressure_time_s = 0.0;
  bool finite = true;  // false if the trajectory went non-finite (unstable)
};
TrajectoryError max_error(const std::vector<plant::StateVector>& trajectory,
                          const std::vector<plant::StateVector>& reference,
                          double control_period_s);

}  // namespace isa::reference
