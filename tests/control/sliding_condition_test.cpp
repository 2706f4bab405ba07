// The sliding-mode property on the law's own design model (Sec. 3.1): spool position applied
// directly (valve dynamics neglected), true states fed back, and a plant whose parameters
// are off from the nominal model by amounts inside B and G. Outside the boundary layer the
// distance to it must shrink at least at the rate eta promises: d(|s| - phi)/dt <= -eta.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "isa/control/sliding_mode_controller.hpp"
#include "isa/plant/plant_model.hpp"
#include "isa/plant/rk4.hpp"

namespace isa::control {
namespace {

struct Perturbation {
  double bulk_modulus_ratio;
  double mass_ratio;
  double land_area_ratio;
};

// The multiplicative error of b (beta/m x areas) and the additive error of g relative to the
// nominal g (beta/m) that a perturbation causes.
double b_ratio(const Perturbation& p) {
  return p.bulk_modulus_ratio / p.mass_ratio * p.land_area_ratio;
}
double g_error(const Perturbation& p) {
  return std::abs(p.bulk_modulus_ratio / p.mass_ratio - 1.0);
}

TEST(SlidingCondition, DistanceToTheBoundaryLayerShrinksAtLeastAtRateEta) {
  const plant::PlantParams nominal = [] {
    plant::PlantParams p = plant::default_plant_params();
    p.friction.coulomb_N = 0.0;  // F = 0: no unmodelled disturbance (Sec. 4.1 folds F into eta)
    p.friction.static_excess_N = 0.0;
    return p;
  }();
  const NominalModel model(nominal);
  const SmcTuning tuning;  // defaults: lambda 45 Hz, eta 500 m/s^3, B 1.48, G 0.32
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double dt = 1e-4;
  int checked_periods = 0;
  double worst_rate = -1e300;  // max of d(|s| - phi)/dt outside the layer
  for (int trial = 0; trial < 12; ++trial) {
    // Parameter errors inside the bounds: b within B (leaving room for the 13% piecewise
    // model error), g within G.
    const Perturbation perturb{1.0 + 0.12 * unit(rng), 1.0 + 0.08 * unit(rng),
                               1.0 + 0.05 * unit(rng)};
    ASSERT_LT(b_ratio(perturb) * (1.0 + ControlGainModel::kRelativeErrorBound), tuning.gain_bound);
    ASSERT_GT(b_ratio(perturb) / (1.0 + ControlGainModel::kRelativeErrorBound),
              1.0 / tuning.gain_bound);
    ASSERT_LT(g_error(perturb), tuning.g_factor);
    plant::PlantParams truth = nominal;
    truth.fluid.bulk_modulus_Pa *= perturb.bulk_modulus_ratio;
    truth.load.mass_kg *= perturb.mass_ratio;
    for (plant::LandParams* land :
         {&truth.valve.land_a, &truth.valve.land_b, &truth.valve.land_c, &truth.valve.land_d}) {
      land->area_gradient_m2_m *= perturb.land_area_ratio;
      land->saturation_area_m2 *= perturb.land_area_ratio;
    }
    const plant::PlantModel plant(truth);
    const plant::SpoolDynamics spool(truth.valve, dt / 20.0);
    SlidingModeController smc(model, tuning);
    const Demand demand{0.050, 0.0, 0.0, 0.0};
    // Seeded initial errors: 20..200 um and up to 20 mm/s, small enough that the spool need
    // not saturate (the promise needs control authority).
    plant::StateVector x =
        plant.rest_state(0.050 + std::copysign(20e-6 + 180e-6 * std::abs(unit(rng)), unit(rng)));
    x[plant::kPistonVelocity] = 0.02 * unit(rng);
    double previous_distance = NAN;
    for (int k = 0; k < 300; ++k) {
      plant::PlantSignals signals;
      plant.derivatives(x, {x[plant::kSpoolPosition], 0.0, truth.fluid.supply_pressure_Pa},
                        &signals);
      plant::SensorFrame frame;
      frame.chamber_pressure_1_Pa = x[plant::kChamberPressure1];
      frame.chamber_pressure_2_Pa = x[plant::kChamberPressure2];
      frame.supply_pressure_Pa = truth.fluid.supply_pressure_Pa;
      frame.return_pressure_Pa = truth.fluid.return_pressure_Pa;
      const StateEstimate truth_estimate{x[plant::kPistonPosition], x[plant::kPistonVelocity],
                                         signals.piston_acceleration_m_s2};
      const SmcOutput out = smc.step(frame, truth_estimate, demand, dt);
      const double distance = std::abs(out.surface_m_s2) - out.boundary_layer_m_s2;
      if (!std::isnan(previous_distance) && previous_distance > 0.0 && distance > 0.0 &&
          !out.spool_saturated) {
        worst_rate = std::max(worst_rate, (distance - previous_distance) / dt);
        ++checked_periods;
      }
      previous_distance = out.spool_saturated ? NAN : distance;
      // Design model: the spool is where the law puts it.
      x[plant::kSpoolPosition] = out.spool_demand_m;
      x[plant::kSpoolVelocity] = 0.0;
      const plant::PlantInputs inputs{out.spool_demand_m, 0.0, truth.fluid.supply_pressure_Pa};
      for (int j = 0; j < 10; ++j) plant::rk4_step(plant, spool, x, inputs, dt / 10.0);
    }
  }
  std::cout << "outside the layer: " << checked_periods
            << " periods, worst d(|s|-phi)/dt = " << worst_rate
            << " m/s^3 (eta = " << tuning.eta_m_s3 << ")\n";
  EXPECT_GT(checked_periods, 20);
  EXPECT_LE(worst_rate, -tuning.eta_m_s3);
}

}  // namespace
}  // namespace isa::control
