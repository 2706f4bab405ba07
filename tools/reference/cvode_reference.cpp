#include "cvode_reference.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "isa/plant/simulated_plant.hpp"
#include "isa/plant/transport_delay.hpp"

namespace isa::reference {
namespace {

using plant::PlantInputs;
using plant::PlantModel;
using plant::StateVector;

void check(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string("CVODE: ") + call +
                             " failed: " + CVodeGetReturnFlagName(flag));
  }
}

// The right-hand side has state-dependent switches that a variable-step integrator cannot
// step across at a tight tolerance. Where the spool reaches its rate limit or the presliding
// element its bound, the model holds that state on the bound by zeroing its derivative (a
// sliding mode), and where the piston touches an end stop the contact force changes law.
// (The cavitation floor needs no event: the gas-release model approaches it smoothly.) All are
// integrated by discontinuity locking, with PlantModel::derivatives() as the only model code:
//  - A free bound clamps the state passed to derivatives() one tolerance unit inside the
//    bound. Nothing changes inside; beyond, the free branch continues continuously, and a root
//    function stops CVODE where the clamp is reached (the step that overshot is interpolated
//    back to the crossing).
//  - There a holding bound becomes active: the state is put exactly onto the bound (a change of
//    one tolerance unit) and derivatives() is evaluated with that component on the bound, where
//    the model zeroes its rate, so it stays there exactly. The root function is now the free
//    branch's rate evaluated one tolerance unit inside, signed outward: the bound is released
//    (free again) where the model starts to pull the state inward, continuously.
//  - An end stop in contact uses the unmodified derivatives() until the piston is 100
//    tolerance units back inside (the contact force vanishes continuously on rebound).
// CVODE is restarted (CVodeReInit) at every such event.
struct Bound {
  int index;      // state component
  double center;  // two-sided: |x - center| <= limit
  double limit;   // floor: x >= limit
  bool floor;
  bool holding;         // the model holds the state on the bound (else: end-stop contact)
  double margin = 0.0;  // one tolerance unit of the component
  bool active = false;
  double side = 0.0;  // outward direction of the active side: +1 or -1

  double inside_limit() const { return floor ? limit + margin : limit - margin; }
  double on_bound() const { return floor ? limit : center + side * limit; }
  double inside_bound() const { return on_bound() - side * margin; }

  // The value derivatives() sees.
  double locked(double x) const {
    if (active) return holding ? on_bound() : x;
    return floor ? std::max(x, inside_limit())
                 : center + std::clamp(x - center, -inside_limit(), inside_limit());
  }
  // Root function while free (positive inside); while active see HybridRhs::roots().
  double free_root(double x) const {
    return floor ? x - inside_limit() : inside_limit() - std::abs(x - center);
  }
  bool on_or_beyond(double x) const { return floor ? x <= limit : std::abs(x - center) >= limit; }
  double contact_root(double x) const { return std::abs(x - center) - (limit - 100.0 * margin); }
  void toggle(double& x) {
    active = !active;
    if (!active) return;
    side = floor ? -1.0 : (x >= center ? 1.0 : -1.0);
    if (holding) x = on_bound();
  }
};

struct HybridRhs {
  const PlantModel* model = nullptr;
  PlantInputs inputs;
  std::vector<Bound> bounds;

  StateVector locked(const StateVector& x) const {
    StateVector xl = x;
    for (const Bound& b : bounds) xl[b.index] = b.locked(x[b.index]);
    return xl;
  }

  void roots(const StateVector& x, double* g) const {
    bool probe = false;
    StateVector inside = locked(x);
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      const Bound& b = bounds[i];
      if (!b.active) {
        g[i] = b.free_root(x[b.index]);
      } else if (!b.holding) {
        g[i] = b.contact_root(x[b.index]);
      } else {
        inside[b.index] = b.inside_bound();
        probe = true;
      }
    }
    if (!probe) return;
    // The free branch's rates of the held components, one tolerance unit inside their bounds:
    // positive (outward) while the model keeps holding them.
    const StateVector rate = model->derivatives(inside, inputs);
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      const Bound& b = bounds[i];
      if (b.active && b.holding) g[i] = b.side * rate[b.index];
    }
  }
};

int plant_rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* hybrid = static_cast<const HybridRhs*>(user_data);
  const Eigen::Map<const StateVector> x(N_VGetArrayPointer(y));
  Eigen::Map<StateVector> dx(N_VGetArrayPointer(ydot));
  dx = hybrid->model->derivatives(hybrid->locked(x), hybrid->inputs);
  return dx.allFinite() ? 0 : 1;  // > 0: recoverable, CVODE retries with a smaller step
}

int plant_roots(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* user_data) {
  const auto* hybrid = static_cast<const HybridRhs*>(user_data);
  hybrid->roots(Eigen::Map<const StateVector>(N_VGetArrayPointer(y)), g);
  return 0;
}

// Uniform in [0, 1) from the top 53 bits: the same on every standard library (unlike
// std::uniform_real_distribution).
double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace

StateVector default_state_scale() {
  StateVector s;
  s[plant::kPistonPosition] = 1e-2;  // m: 1e-12 m at rtol 1e-10
  s[plant::kPistonVelocity] = 1.0;   // m/s: full-spool speed is ~0.3-0.4 m/s
  s[plant::kLoadPosition] = 1e-2;
  s[plant::kLoadVelocity] = 1.0;
  s[plant::kChamberPressure1] = 1e7;  // Pa: half the supply, 1e-3 Pa at rtol 1e-10
  s[plant::kChamberPressure2] = 1e7;
  s[plant::kSpoolPosition] = 1e-4;       // m: a sixth of the spool range
  s[plant::kSpoolVelocity] = 0.1;        // m/s: the rate limit is 0.15 m/s
  s[plant::kFrictionDeflection] = 1e-7;  // m: the presliding bound is 0.6e-6 m
  s[plant::kOilDelivered1] = 1e-5;       // m^3: the chamber volume at mid-stroke is ~2e-5
  s[plant::kOilDelivered2] = 1e-5;
  return s;
}

struct CvodeReference::Impl {
  Impl(const plant::PlantParams& params, double rtol_in, double initial_position_m,
       const StateVector& scale)
      : model(params),
        delay(params.valve.delay_s, params.integration.control_period_s,
              params.integration.substeps),
        period_s(params.integration.control_period_s),
        substeps(params.integration.substeps),
        rtol(rtol_in) {
    const double start =
        initial_position_m >= 0.0 ? initial_position_m : 0.5 * params.geometry.stroke_m;
    rhs.model = &model;
    rhs.inputs.supply_pressure_Pa = params.fluid.supply_pressure_Pa;
    // The constraints PlantModel::project() enforces on RK4, plus the end-stop contact.
    const double stroke = params.geometry.stroke_m;
    rhs.bounds = {
        {plant::kSpoolVelocity, 0.0, params.valve.rate_limit_m_s, false, true},
        {plant::kFrictionDeflection, 0.0, model.friction().max_deflection_m(), false, true},
        {plant::kPistonPosition, 0.5 * stroke, 0.5 * stroke, false, false},
    };
    for (Bound& b : rhs.bounds) b.margin = rtol * (scale[b.index] + std::abs(b.center) + b.limit);
    delay.fill(0.0);
    rhs.inputs.spool_demand_m = delay.delayed(0);
    state = model.rest_state(start);
  }

  // Creates the CVODE objects; if it throws, ~Impl frees what it created.
  void setup(const StateVector& scale) {
    check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
    y = N_VNew_Serial(plant::kStateSize, context);
    abstol = N_VNew_Serial(plant::kStateSize, context);
    if (y == nullptr || abstol == nullptr) throw std::runtime_error("CVODE: N_VNew_Serial failed");
    Eigen::Map<StateVector>(N_VGetArrayPointer(y)) = state;
    Eigen::Map<StateVector>(N_VGetArrayPointer(abstol)) = rtol * scale;

    roots_found.assign(rhs.bounds.size(), 0);
    root_values.assign(rhs.bounds.size(), 0.0);
    settle();
    state = Eigen::Map<const StateVector>(N_VGetArrayPointer(y));

    mem = CVodeCreate(CV_BDF, context);
    if (mem == nullptr) throw std::runtime_error("CVODE: CVodeCreate failed");
    check(CVodeInit(mem, plant_rhs, 0.0, y), "CVodeInit");
    check(CVodeSVtolerances(mem, rtol, abstol), "CVodeSVtolerances");
    check(CVodeSetUserData(mem, &rhs), "CVodeSetUserData");
    check(CVodeSetMaxNumSteps(mem, 100000), "CVodeSetMaxNumSteps");
    matrix = SUNDenseMatrix(plant::kStateSize, plant::kStateSize, context);
    solver = SUNLinSol_Dense(y, matrix, context);
    if (matrix == nullptr || solver == nullptr) throw std::runtime_error("CVODE: dense solver");
    check(CVodeSetLinearSolver(mem, solver, matrix), "CVodeSetLinearSolver");  // Newton default
    const auto bounds = static_cast<int>(rhs.bounds.size());
    check(CVodeRootInit(mem, bounds, plant_roots), "CVodeRootInit");
    std::vector<int> direction(rhs.bounds.size(), -1);  // only falling through zero switches
    check(CVodeSetRootDirection(mem, direction.data()), "CVodeSetRootDirection");
    check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  }

  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
    if (solver != nullptr) SUNLinSolFree(solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (abstol != nullptr) N_VDestroy(abstol);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  // Adds the counters CVODE keeps since the last (re)initialisation to `totals`.
  void accumulate(CvodeStats& totals) const {
    long steps = 0, rhs_evals = 0, lin_rhs_evals = 0, jac_evals = 0, etf = 0, ncf = 0;
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &rhs_evals);
    CVodeGetNumLinRhsEvals(mem, &lin_rhs_evals);
    CVodeGetNumJacEvals(mem, &jac_evals);
    CVodeGetNumErrTestFails(mem, &etf);
    CVodeGetNumNonlinSolvConvFails(mem, &ncf);
    totals.steps += steps;
    totals.rhs_evals += rhs_evals + lin_rhs_evals;
    totals.jacobian_evals += jac_evals;
    totals.error_test_fails += etf;
    totals.nonlinear_conv_fails += ncf;
  }

  // Brings the bound modes in line with the state and inputs before CVODE (re)starts. Roots are
  // only found where a root function falls through zero during a step, so two cases need
  // checking here: a free bound the state already lies beyond (e.g. a start on a stop), which
  // becomes active, and an active one whose root function an input change or another bound's
  // event has taken to or below zero, which is released. A holding bound released onto its
  // bound stays free (its free branch points inward).
  void settle() {
    double* x = N_VGetArrayPointer(y);
    std::vector<double>& g = root_values;
    for (Bound& b : rhs.bounds) {
      if (!b.active && b.on_or_beyond(x[b.index])) {
        b.toggle(x[b.index]);
        ++finished.events;
      }
    }
    rhs.roots(Eigen::Map<const StateVector>(x), g.data());
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (rhs.bounds[i].active && g[i] <= 0.0) {
        rhs.bounds[i].active = false;
        ++finished.events;
      }
    }
  }

  // Restarts CVODE at the current point (order 1, fresh step size and Jacobian): the right-hand
  // side changes discontinuously here (new input or constraint mode), so no history carries over.
  void reinit() {
    settle();
    accumulate(finished);
    ++finished.reinits;
    check(CVodeReInit(mem, t, y), "CVodeReInit");
  }

  // Integrates with the current inputs from t to t_end, stopping at every constraint event.
  void integrate_to(double t_end) {
    int events_here = 0;
    while (t < t_end) {
      check(CVodeSetStopTime(mem, t_end), "CVodeSetStopTime");
      sunrealtype t_reached = t;
      const int flag = CVode(mem, t_end, y, &t_reached, CV_NORMAL);
      check(flag, "CVode");
      if (flag != CV_ROOT_RETURN) {
        t = t_end;
        return;
      }
      if (t_reached <= t && ++events_here > 100) {
        throw std::runtime_error("CVODE: constraint events do not advance at t = " +
                                 std::to_string(t));
      }
      t = t_reached;
      std::vector<int>& found = roots_found;
      check(CVodeGetRootInfo(mem, found.data()), "CVodeGetRootInfo");
      double* x = N_VGetArrayPointer(y);
      for (std::size_t i = 0; i < found.size(); ++i) {
        Bound& b = rhs.bounds[i];
        if (found[i] != 0) {
          b.toggle(x[b.index]);
          ++finished.events;
        }
      }
      reinit();
    }
  }

  void advance() {
    delay.push(command);
    const double h = period_s / substeps;
    const auto first_substep = static_cast<double>(period) * substeps;
    int i = 0;
    while (i < substeps) {
      const double u = delay.delayed(i);
      int end = i + 1;  // one interval over all following sub-steps with the same input
      while (end < substeps && delay.delayed(end) == u) ++end;
      if (u != rhs.inputs.spool_demand_m || inputs_changed) {
        rhs.inputs.spool_demand_m = u;
        inputs_changed = false;
        reinit();
      }
      // Interval ends on SimulatedPlant's sub-step grid; the last one exactly on the period.
      integrate_to(end == substeps ? static_cast<double>(period + 1) * period_s
                                   : (first_substep + end) * h);
      i = end;
    }
    ++period;
    state = Eigen::Map<const StateVector>(N_VGetArrayPointer(y));
  }

  PlantModel model;
  plant::TransportDelay delay;
  double period_s;
  int substeps;
  double rtol;
  HybridRhs rhs;
  std::vector<int> roots_found;
  std::vector<double> root_values;
  double command = 0.0;
  bool inputs_changed = false;
  double t = 0.0;
  std::uint64_t period = 0;
  StateVector state;
  CvodeStats finished;

  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* mem = nullptr;
};

CvodeReference::CvodeReference(const plant::PlantParams& params, double rtol,
                               double initial_position_m, const StateVector& state_scale)
    : impl_(std::make_unique<Impl>(params, rtol, initial_position_m, state_scale)) {
  impl_->setup(state_scale);
}

CvodeReference::~CvodeReference() = default;

void CvodeReference::apply_valve_command(double spool_demand_m) {
  const double range = impl_->model.params().valve.spool_range_m;
  impl_->command = std::isfinite(spool_demand_m) ? std::clamp(spool_demand_m, -range, range) : 0.0;
}

void CvodeReference::advance() {
  impl_->advance();
}

void CvodeReference::set_external_force(double force_N) {
  impl_->rhs.inputs.external_force_N = force_N;
  impl_->inputs_changed = true;
}

void CvodeReference::set_supply_pressure(double pressure_Pa) {
  impl_->rhs.inputs.supply_pressure_Pa = pressure_Pa;
  impl_->inputs_changed = true;
}

const StateVector& CvodeReference::state() const {
  return impl_->state;
}
double CvodeReference::time_s() const {
  return static_cast<double>(impl_->period) * impl_->period_s;
}
std::uint64_t CvodeReference::period_count() const {
  return impl_->period;
}
const PlantModel& CvodeReference::model() const {
  return impl_->model;
}
double CvodeReference::rtol() const {
  return impl_->rtol;
}

CvodeStats CvodeReference::stats() const {
  CvodeStats totals = impl_->finished;
  impl_->accumulate(totals);
  return totals;
}

double state_constraint_violation(const PlantModel& model, const StateVector& x) {
  const plant::PlantParams& p = model.params();
  const double rate = p.valve.rate_limit_m_s;
  const double bound = model.friction().max_deflection_m();
  const double floor = p.fluid.cavitation_pressure_Pa;
  return std::max({0.0, (std::abs(x[plant::kSpoolVelocity]) - rate) / rate,
                   (std::abs(x[plant::kFrictionDeflection]) - bound) / bound,
                   (floor - x[plant::kChamberPressure1]) / floor,
                   (floor - x[plant::kChamberPressure2]) / floor});
}

std::vector<double> aggressive_spool_demands(const plant::PlantParams& params, std::uint64_t seed,
                                             double duration_s) {
  const double period = params.integration.control_period_s;
  const double range = params.valve.spool_range_m;
  const double stroke = params.geometry.stroke_m;
  const auto periods = static_cast<std::size_t>(std::lround(duration_s / period));
  const auto sine_begin = static_cast<std::size_t>(std::lround(0.30 / period));
  const auto sine_end = static_cast<std::size_t>(std::lround(0.40 / period));
  constexpr double kSineHz = 40.0;
  // Hold times are steered by the plant itself (its true position at each step), so the
  // piston roams over the stroke without reaching a stop whatever the parameters: a step
  // towards the current target position is held 14..20 ms, a step away from it 5..6 ms. The
  // target is redrawn, alternately in the lower and the upper third of the stroke, when the
  // piston comes within 5% of the stroke of it or after 150 ms.
  plant::SimulatedPlant plant(params);
  std::mt19937_64 rng(seed);
  std::vector<double> demands(periods, 0.0);
  double target = 0.5 * stroke;
  double next_target_s = 0.0;
  bool upper = true;
  double sign = 1.0;
  std::size_t k = 0;
  const auto run = [&](std::size_t end, auto demand) {
    for (; k < end; ++k) {
      demands[k] = demand(k);
      plant.apply_valve_command(demands[k]);
      plant.advance();
    }
  };
  while (k < periods) {
    if (k >= sine_begin && k < sine_end) {
      run(sine_end, [&](std::size_t i) {
        const double t = static_cast<double>(i - sine_begin) * period;
        return range * std::sin(2.0 * std::numbers::pi * kSineHz * t);
      });
      continue;
    }
    const double t = static_cast<double>(k) * period;
    if (t >= next_target_s ||
        std::abs(plant.state()[plant::kPistonPosition] - target) < 0.05 * stroke) {
      upper = !upper;  // alternately in the lower and the upper third of the stroke
      target = stroke * ((upper ? 0.60 : 0.10) + 0.30 * uniform(rng));
      next_target_s = t + 0.15;
    }
    const bool towards = sign * (target - plant.state()[plant::kPistonPosition]) > 0.0;
    const double hold_s = towards ? 14e-3 + 6e-3 * uniform(rng) : 5e-3 + 1e-3 * uniform(rng);
    const std::size_t end =
        std::min({periods, k + static_cast<std::size_t>(std::lround(hold_s / period)),
                  k < sine_begin ? sine_begin : periods});
    run(end, [&](std::size_t) { return sign * range; });
    sign = -sign;
  }
  return demands;
}

std::vector<StateVector> simulate_rk4(const plant::PlantParams& params,
                                      const std::vector<double>& demands,
                                      double initial_position_m) {
  plant::SimulatedPlant plant(params, initial_position_m);
  std::vector<StateVector> states;
  states.reserve(demands.size());
  for (const double demand : demands) {
    plant.apply_valve_command(demand);
    plant.advance();
    states.push_back(plant.state());
  }
  return states;
}

std::vector<StateVector> simulate_cvode(const plant::PlantParams& params,
                                        const std::vector<double>& demands, double rtol,
                                        double initial_position_m, CvodeStats* stats) {
  CvodeReference reference(params, rtol, initial_position_m);
  std::vector<StateVector> states;
  states.reserve(demands.size());
  for (const double demand : demands) {
    reference.apply_valve_command(demand);
    reference.advance();
    states.push_back(reference.state());
  }
  if (stats != nullptr) *stats = reference.stats();
  return states;
}

TrajectoryError max_error(const std::vector<StateVector>& trajectory,
                          const std::vector<StateVector>& reference, double control_period_s) {
  if (trajectory.size() != reference.size()) {
    throw std::invalid_argument("max_error: trajectories differ in length");
  }
  TrajectoryError e;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const StateVector& x = trajectory[k];
    const StateVector& r = reference[k];
    if (!x.allFinite()) {
      e.finite = false;
      e.position_m = e.velocity_m_s = e.pressure_Pa = e.spool_m = HUGE_VAL;
      return e;
    }
    const double t = static_cast<double>(k + 1) * control_period_s;
    const double dy = std::abs(x[plant::kPistonPosition] - r[plant::kPistonPosition]);
    const double dp = std::max(std::abs(x[plant::kChamberPressure1] - r[plant::kChamberPressure1]),
                               std::abs(x[plant::kChamberPressure2] - r[plant::kChamberPressure2]));
    if (dy > e.position_m) {
      e.position_m = dy;
      e.position_time_s = t;
    }
    if (dp > e.pressure_Pa) {
      e.pressure_Pa = dp;
      e.pressure_time_s = t;
    }
    e.velocity_m_s =
        std::max(e.velocity_m_s, std::abs(x[plant::kPistonVelocity] - r[plant::kPistonVelocity]));
    e.spool_m = std::max(e.spool_m, std::abs(x[plant::kSpoolPosition] - r[plant::kSpoolPosition]));
  }
  return e;
}

}  // namespace isa::reference
