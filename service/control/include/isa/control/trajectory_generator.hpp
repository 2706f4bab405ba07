// Constrained third-order trajectory generator (paper Sec. 7, Fig. 26; Zanasi and Morselli,
// IEEE CCA 2002; shared/reference/zanasi-morselli.md), with the acceleration limits of
// Table 6 from the live pressures and the paper's series smoothing filter.
//
// ZanasiMorselliGenerator: a triple integrator x''' = u, |u| <= U, driven by the switching law
// towards a fixed target r (r' = r'' = 0). Normalised errors y = (x - r)/U, y' = x'/U,
// y'' = x''/U; bounds y'_M = v_max/U, y'_m = v_min/U, y''_M = a_max/U, y''_m = a_min/U
// (v_min, a_min < 0, signed). Per evaluation:
//   delta = y' + y''|y''|/2,  s = sgn(delta)
//   sigma = y + s y' y'' - (y''^3/6)(1 - 3|s|) + (s/4) sqrt(2 (y''^2 + 2 s y')^3)
//   nu+   = y - y''_M (y''^2 - 2y')/4 - (y''^2 - 2y')^2/(8 y''_M) - y''(3y' - y''^2)/3
//   nu-   = y - y''_m (y''^2 + 2y')/4 - (y''^2 + 2y')^2/(8 y''_m) + y''(3y' + y''^2)/3
//   Sigma = nu+ if y'' <= y''_M and y' <= y''^2/2 - y''_M^2;
//           nu- if y'' >= y''_m and y' >= y''_m^2 - y''^2/2;  sigma otherwise
//   u_c   = -U sgn{Sigma + (1 - |sgn Sigma|)[delta + (1 - |sgn delta|) y'']}
//   u_a(a) = -U sgn(y'' - a);  delta_v = y''|y''| + 2(y' - v)
//   u_v(v) = sat[u_a(y''_m), u_a(y''_M)](-U sgn{delta_v + (1 - |sgn delta_v|) y''})
//   u     = min(max(u_c, u_v(y'_m)), u_v(y'_M))
// (s multiplies the y'y'' term of sigma, and nu- takes the signed y''_m: the two errors of an
// early public port are avoided.) Evaluated per sub-step of h = dt/substeps (the law chatters
// at the sampling rate; ~10 sub-steps per 10 kHz tick keep the ripple <= 0.08 m/s^2) and
// integrated exactly with u held: x += x'h + x''h^2/2 + uh^3/6, x' += x''h + uh^2/2, x'' += uh.
// Direction convention: every limit is in absolute direction, not relative to the move.
// max_* bound motion towards +x and min_* towards -x, so an extension (target above) speeds up
// on max_acceleration and brakes on min_acceleration, and a retraction speeds up on the
// negative limit min_acceleration and brakes on the positive one (Table 6: the limits belong
// to the chambers, not to the move).
// Acceleration limits held exactly: over a sub-step u is cut so that the acceleration lands on
// a limit instead of passing it (the landing snapped to the limit against rounding), and at
// the limit the law gives u = 0 (sgn 0 in u_a), so a plateau is the limit itself. The law
// alone would chatter inside the limit, between a_lim and a_lim -/+ U h, whose mean falls
// U h/2 short of it: along a long braking plateau the state then drifts off its switching
// surface by (U h/2) T^2/2 (2.4 um over 22 ms) and overshoots (+10 / -5 m/s^2, 30 mm: 3.8%
// late). The cut only lowers |u| and never passes a limit, so |u| <= U still holds.
// Switch location: held for a whole sub-step, u switches up to h late, which leaves the
// trajectory up to v h (4.5 um at 0.45 m/s, h = 10 us) off its switching surface; it then
// misses the target at rest and needs a corrective move of a few ms. So when the law at the
// end of a sub-step differs from the u held over it, the switching instant inside the
// sub-step may be located by bisection (switch_refinement_iterations halvings of h, the law
// evaluated on the exactly integrated state) and the sub-step integrated exactly in two
// pieces. A switch is classified by its cause: a switching surface crossed (u_c changed);
// else a velocity limit approached; else an acceleration limit reached. Along a surface or a
// limit the law chatters (u flips every one to three sub-steps), and locating every flip
// would cost ten evaluations per sub-step:
//  - a limit switch is located when it is the first of its kind for 8 sub-steps: reaching a
//    limit is a switch out of a quiet stretch;
//  - a surface switch is located when the law, looking one sub-step ahead with the new u, has
//    not switched back: a crossing, not a flip of the chatter. Leaving a limit (the end of an
//    acceleration plateau or of the cruise) is a surface switch in the middle of the limit's
//    chatter, which a quiet-stretch rule never locates: with +40 / -20 m/s^2 a 5 mm move then
//    braked up to a sub-step late, stopped 1.8 um short and needed a 3 ms corrective move
//    (7% over the optimum). The look-ahead is the next sub-step's end evaluation when the
//    target and limits stay, so the chatter costs no extra evaluations then. A surface switch
//    is located at the earlier of the surface crossing and a velocity-law switch in the same
//    sub-step (else a velocity limit reached there was passed by up to a h / 2). A sub-step is
//    split once, or twice when a velocity limit is reached and left in it (a cruise of zero
//    length: the move just reaches the limit; else it brakes up to a sub-step late, 1.6%);
//  - nothing is located once settled at the target (|x - r| <= 100 U h^3, |x'| <= 100 U h^2,
//    |x''| <= 100 U h: 0.2 nm, 20 um/s, 2 m/s^2 at U = 2000, h = 10 us), where the chatter
//    about the target would otherwise be located on most sub-steps.
// Measured with 10 halvings, 10 sub-steps of 10 us (tests/control/trajectory_generator_test.cpp:
// seeded rest-to-rest moves of 0.5-80 mm, nine limit sets from 3 to 94 m/s^2, symmetric and
// both asymmetric orderings, timed against the closed-form optimum, arrival |x - r| < 1 um
// and |x'| < 1e-4 m/s for good): over 20 seeds (28 000 moves) the worst arrival is at 0.9991
// of the optimum with the accelerating limit larger, 0.9996 with it smaller, 0.9993 with
// symmetric limits (the window is entered a little before rest), where the tests require
// 1.02; the velocity limit is kept to 1e-5 relative, fixed acceleration limits exactly.
// 0 halvings gives plain sub-stepping (up to 16% late).
//
// ConstrainedTrajectoryGenerator adds, per sub-step:
//  - acceleration limits from the live supply and return pressures (Table 6, Eq. 42-46),
//    nominal mass m, areas A1, A2, and the full-spool effective land areas A_xM of the nominal
//    model (lands named as in Eq. 3: d supply -> 1, c 1 -> return, b supply -> 2, a 2 ->
//    return). With v the generator's velocity (the "filtered velocity demand") as it will be
//    once its acceleration is removed at the jerk limit, v = x' + x''|x''| / (2U) (= U delta):
//      extension, v >= 0: a chamber must pass the flow A_i v through a fully open land, so
//        P1M = Ps - (v A1 / (kv A_dM))^2                 (Eq. 43)
//        P2m = Pr + (v A2 / (kv A_aM))^2                 (Eq. 44; the paper names this land c)
//        a_max = (P1M A1 - P2m A2) / m                   (Eq. 45)
//        a_min = -(Ps A2 - Pr A1) / m                    (Table 6: chamber 2 at supply)
//      retraction, v < 0, the mirror image:
//        P2M = Ps - (v A2 / (kv A_bM))^2,  P1m = Pr + (v A1 / (kv A_cM))^2
//        a_min = (P1m A1 - P2M A2) / m                   (Table 6)
//        a_max = (Ps A1 - Pr A2) / m                     (Eq. 46)
//    The paper puts the unpressurised chamber at 0 bar (Ps A1/m, -Ps A2/m); here it is at
//    return pressure, 25..36 N (0.5%) more conservative and continuous at v = 0, where both
//    directions give the same limits. Why the settling velocity: the accelerating limit
//    falls steeply near the velocity limit (21.7 m/s^2 at 0.40 m/s, 2.7 at 0.45), at up to
//    ~8000 m/s^3 along the trajectory, faster than the acceleration may fall (U = 2000), so
//    limits taken at x' would be overrun by up to ~8 m/s^2. The settling velocity does not
//    change while the acceleration ramps down at -U, so the limit it gives stays put; and the
//    limit in the direction of the acceleration taken there is never looser than the one at
//    x' (it shrinks as the velocity grows in that direction). Pressures are clamped to [Pr, Ps],
//    the limits to [acceleration_floor, acceleration_cap] in magnitude (the law needs a_min < 0 <
//    a_max; a collapsed supply then slows the trajectory instead of stalling it). A non-finite
//    pressure reading is replaced by the nominal pressure.
//  - the series smoothing filter (Sec. 7, 200 Hz): four equal real poles at
//    series_filter_pole_hz (a LinearDemandFilter) fed with the generator position every
//    sub-step. Its impulse response is positive with unit area, so its step response does
//    not overshoot and its position, velocity, acceleration and jerk stay within the
//    generator's own range of each (each is a weighted average of the generator's); the
//    derivatives are the filter's exact, consistent ones. It delays the demand by 4/w
//    (3.2 ms at 200 Hz).
// The target is clamped to the stroke; a non-finite target holds the last finite one.
// step() and reset() are RT-safe (no allocation, no exceptions); constructors and validate()
// are not.
#pragma once

#include <array>

#include "isa/config/field_visitor.hpp"
#include "isa/control/demand.hpp"
#include "isa/control/linear_demand_filter.hpp"
#include "isa/control/nominal_model.hpp"

namespace isa::control {

// Bounds of the triple integrator; min_* are signed (negative).
struct MotionLimits {
  double max_velocity_m_s = 0.45;
  double min_velocity_m_s = -0.45;
  double max_acceleration_m_s2 = 30.0;
  double min_acceleration_m_s2 = -30.0;
  double jerk_m_s3 = 2000.0;  // U
  bool operator==(const MotionLimits&) const = default;
};

class ZanasiMorselliGenerator {
 public:
  static constexpr int kDefaultSwitchRefinement = 10;

  // `switch_refinement_iterations` >= 0 (see above). Starts at rest at 0.
  explicit ZanasiMorselliGenerator(int switch_refinement_iterations = kDefaultSwitchRefinement);

  // The switching law: the jerk u for `state` (position, velocity, acceleration) towards
  // `target_m`. RT-safe.
  static double jerk_command(const Demand& state, double target_m, const MotionLimits& limits);

  // RT-safe. Starts at `state` (its jerk is ignored).
  void reset(const Demand& state);
  // RT-safe. One sub-step of `h_s`; returns the new state, whose jerk is the last u applied.
  const Demand& substep(double target_m, const MotionLimits& limits, double h_s);
  // RT-safe. `substeps` sub-steps over `dt_s`.
  const Demand& step(double target_m, const MotionLimits& limits, double dt_s, int substeps);
  const Demand& state() const { return state_; }

 private:
  int refinement_;
  Demand state_;
  struct Law {
    double jerk_m_s3;           // u
    double position_jerk_m_s3;  // u_c, before the velocity and acceleration limits
    double velocity_signature;  // the two velocity laws before saturation, combined
  };
  static Law law(const Demand& state, double target_m, const MotionLimits& limits);

  // The law at the current state for the last target and limits (saves an evaluation per
  // sub-step while they are unchanged).
  bool cached_ = false;
  Law cached_law_{0.0, 0.0, 0.0};
  double cached_target_m_ = 0.0;
  MotionLimits cached_limits_;
  // What switched between two evaluations of the law, in this order of precedence.
  enum class Switch { kNone, kSurface, kVelocityLimit, kAccelerationLimit };
  static Switch switch_between(const Law& before, const Law& after);
  // Whether `l` still agrees with `before` in what switched (`kind`).
  static bool agrees(Switch kind, const Law& before, const Law& l);
  static int limit_index(Switch limit) { return limit == Switch::kVelocityLimit ? 0 : 1; }
  // Within kSettledBand sub-steps' worth of jerk (U h, U h^2, U h^3) of rest at the target.
  static constexpr double kSettledBand = 100.0;
  static bool settled(const Demand& state, double target_m, double jerk_m_s3, double h_s);
  // Sub-steps since the last velocity-limit and acceleration-limit switch.
  static constexpr int kQuietSubsteps = 8;
  std::array<int, 2> quiet_{kQuietSubsteps, kQuietSubsteps};
  // The law one sub-step ahead with the u now held, from the last surface switch's look-ahead.
  bool ahead_cached_ = false;
  double ahead_h_s_ = 0.0;
  Law ahead_law_{0.0, 0.0, 0.0};
};

class ConstrainedTrajectoryGenerator {
 public:
  struct Params {
    double velocity_limit_m_s = 0.45;       // Sec. 7: the measured maximum velocity
    double jerk_limit_m_s3 = 2000.0;        // Sec. 7: 2e6 mm/s^3
    int substeps = 10;                      // sub-steps per step()
    int switch_refinement_iterations = 10;  // bisection halvings locating a switch (0: none)
    double series_filter_pole_hz = 200.0;   // Sec. 7: "a linear filter ... of 200 Hz"
    double acceleration_floor_m_s2 = 1.0;   // smallest |limit| the pressures may give
    double acceleration_cap_m_s2 = 200.0;   // largest |limit| (Table 6 at rest: 94 / 65 m/s^2)

    void describe(config::FieldVisitor& visitor);
    // Throws config::ConfigError naming each bad field, its value and the allowed range.
    void validate() const;
  };

  // Per-move caps below the configured limits (e.g. a motion command's own limits, or a
  // stop's deceleration); 0 leaves that limit as configured. Magnitudes, applied to both
  // directions; a cap above the configured limit has no effect.
  struct LimitCaps {
    double velocity_m_s = 0.0;
    double acceleration_m_s2 = 0.0;
    double jerk_m_s3 = 0.0;
  };

  struct Output {
    Demand demand;          // after the series filter: what the controller follows
    Demand generator;       // the triple integrator, before the filter
    MotionLimits limits;    // of the last sub-step
    double target_m = 0.0;  // clamped to the stroke
  };

  // `model` must outlive the generator. Throws config::ConfigError on bad params. Starts at
  // rest at 0.
  ConstrainedTrajectoryGenerator(const NominalModel& model, const Params& params);

  // Table 6 / Eq. 42-46 limits at generator velocity `velocity_m_s`, within the caps. RT-safe.
  MotionLimits limits(double velocity_m_s, double supply_pressure_Pa,
                      double return_pressure_Pa) const;
  // RT-safe. One control period towards `target_m` with the measured pressures.
  const Output& step(double target_m, double supply_pressure_Pa, double return_pressure_Pa,
                     double dt_s);
  // RT-safe. The filter starts at `state` (position and derivatives up to jerk) and the
  // generator at the input the filter would be following there, so the output continues from
  // it without a jump; the target becomes its position.
  void reset(const Demand& state);
  void reset(double position_m) { reset(Demand{position_m, 0.0, 0.0, 0.0}); }
  // RT-safe. Takes effect at the next step(); kept across reset().
  void set_limit_caps(const LimitCaps& caps) { caps_ = caps; }

  const Output& output() const { return output_; }
  const Params& params() const { return params_; }
  const LimitCaps& limit_caps() const { return caps_; }

 private:
  double jerk_limit_m_s3() const;

  const NominalModel* model_;
  Params params_;
  double full_area_d_m2_, full_area_c_m2_, full_area_b_m2_, full_area_a_m2_;
  ZanasiMorselliGenerator generator_;
  LinearDemandFilter filter_;
  LimitCaps caps_;
  Output output_;
};

}  // namespace isa::control
