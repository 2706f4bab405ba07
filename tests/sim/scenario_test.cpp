// Scenario files: strict loading (every problem named, all at once), defaults, round trip,
// and the separation of plant overrides from the controller's nominal model.
#include "isa/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "isa/config/field_visitor.hpp"
#include "isa/service/fault.hpp"
#include "isa/sim/runner.hpp"

namespace isa::sim {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "test.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioFile, EmptyFileGivesTheDefaults) {
  const Scenario s = parse_scenario("", "empty.yaml");
  EXPECT_EQ(s.controller, ControllerChoice::kSlidingMode);
  EXPECT_EQ(s.sensors, SensorChoice::kTable4);
  EXPECT_EQ(s.demand.kind, DemandKind::kStep);
  EXPECT_DOUBLE_EQ(s.demand.amplitude_m, 0.004);
  EXPECT_DOUBLE_EQ(s.smc.lambda_rad_s, 2.0 * std::numbers::pi * 45.0);
}

TEST(ScenarioFile, ReadsValuesAndRoundTrips) {
  const Scenario s = parse_scenario(R"(
controller:
  kind: linear
  nominal: {mass_kg: 80}
plant: {mass_kg: 154, compliance_stiffness_N_m: 4.65e6}
sensors: ideal
demand: {kind: sine, amplitude_m: 0.001, frequency_hz: 20}
duration_s: 0.5
)",
                                    "s.yaml");
  EXPECT_EQ(s.controller, ControllerChoice::kLinear);
  EXPECT_EQ(s.sensors, SensorChoice::kIdeal);
  EXPECT_EQ(s.demand.kind, DemandKind::kSine);
  EXPECT_DOUBLE_EQ(s.plant.mass_kg, 154.0);
  EXPECT_DOUBLE_EQ(s.nominal.mass_kg, 80.0);
  EXPECT_DOUBLE_EQ(s.duration_s, 0.5);
  const Scenario again = parse_scenario(to_yaml(s), "round trip");
  EXPECT_EQ(to_yaml(again), to_yaml(s));
}

TEST(ScenarioFile, SmcInversionIsAChoice) {
  EXPECT_EQ(parse_scenario("", "empty.yaml").smc.inversion, control::GainInversionKind::kPiecewise);
  const Scenario s =
      parse_scenario("controller: {smc: {inversion: exact, eta_m_s3: 400}}", "s.yaml");
  EXPECT_EQ(s.smc.inversion, control::GainInversionKind::kExact);
  EXPECT_DOUBLE_EQ(s.smc.eta_m_s3, 400.0);
  EXPECT_EQ(parse_scenario(to_yaml(s), "round trip").smc.inversion,
            control::GainInversionKind::kExact);
  EXPECT_NE(to_yaml(s).find("inversion: exact"), std::string::npos) << to_yaml(s);
  const std::string what = error_of("controller: {smc: {inversion: newton}}");
  EXPECT_NE(what.find("test.yaml: controller.smc.inversion = 'newton' is not one of: piecewise, "
                      "exact"),
            std::string::npos)
      << what;
}

TEST(ScenarioFile, EveryProblemNamedAtOnce) {
  const std::string what = error_of(R"(
duration_s: .nan
sensors: perfect
controller:
  kind: pid
  smc: {lambda_hz: 45}
plant: {mass_kg: -3}
demand:
  amplitude_m: four
  pole_hz: 100
  pole_hz: 200
)");
  EXPECT_NE(what.find("duration_s"), std::string::npos) << what;
  EXPECT_NE(what.find("sensors = 'perfect' is not one of: ideal, table4"), std::string::npos)
      << what;
  EXPECT_NE(what.find("controller.kind = 'pid'"), std::string::npos) << what;
  EXPECT_NE(what.find("controller.smc.lambda_hz is not a known key"), std::string::npos) << what;
  EXPECT_NE(what.find("plant.mass_kg = -3 is outside the allowed range [0, 10000]"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("demand.amplitude_m = 'four' is not a number"), std::string::npos) << what;
  EXPECT_NE(what.find("demand.pole_hz is given more than once"), std::string::npos) << what;
  EXPECT_NE(what.find("test.yaml: "), std::string::npos) << what;
}

TEST(ScenarioFile, CrossFieldAndStructureErrors) {
  EXPECT_NE(error_of("demand: 3").find("demand must be a section"), std::string::npos);
  EXPECT_NE(
      error_of("start_position_m: 0.099\ndemand: {amplitude_m: 0.004}").find("leaves the stroke"),
      std::string::npos);
  EXPECT_NE(error_of("demand: {kind: stepped_sine, sweep_min_hz: 50, sweep_max_hz: 10}")
                .find("sweep_min_hz"),
            std::string::npos);
  EXPECT_NE(error_of("- 1\n- 2").find("expected a map"), std::string::npos);
  EXPECT_NE(error_of("a: [").find("not valid YAML"), std::string::npos);
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), config::ConfigError);
}

TEST(ScenarioFile, PlantOverridesLeaveTheNominalModelAlone) {
  Scenario s;
  s.plant.mass_kg = 231.0;
  s.plant.bulk_modulus_Pa = 0.6e9;
  s.plant.compliance_stiffness_N_m = 4.65e6;
  const plant::PlantParams p = plant_params(s);
  const plant::PlantParams n = nominal_params(s);
  EXPECT_DOUBLE_EQ(p.load.mass_kg, 231.0);
  EXPECT_DOUBLE_EQ(p.fluid.bulk_modulus_Pa, 0.6e9);
  EXPECT_TRUE(p.load.compliance.enabled);
  EXPECT_DOUBLE_EQ(n.load.mass_kg, 77.0);
  EXPECT_DOUBLE_EQ(n.fluid.bulk_modulus_Pa, 1.2e9);
  EXPECT_FALSE(n.load.compliance.enabled);
  s.nominal.mass_kg = 100.0;
  EXPECT_DOUBLE_EQ(nominal_params(s).load.mass_kg, 100.0);
  // Ideal sensors: exact channels; Table 4: quantised with seeded noise.
  s.sensors = SensorChoice::kIdeal;
  EXPECT_TRUE(plant_params(s).sensors.ideal);
  s.sensors = SensorChoice::kTable4;
  EXPECT_FALSE(plant_params(s).sensors.ideal);
  EXPECT_TRUE(plant_params(s).sensors.noise_enabled);
}

TEST(Runner, DeterministicAndStableOnTheNominalStep) {
  Scenario s;
  const RunResult a = run_scenario(s);
  const RunResult b = run_scenario(s);
  ASSERT_EQ(a.trace.size(), 3000u);
  EXPECT_EQ(a.trace.back().position_m, b.trace.back().position_m);
  ASSERT_TRUE(a.summary.step.has_value());
  EXPECT_FALSE(a.summary.unstable);
  EXPECT_LT(a.summary.step->overshoot_pct, 3.0);
  // The controller internals are logged.
  EXPECT_NE(a.trace[500].smc_boundary_layer_m_s2, 0.0);
  EXPECT_NE(trace_csv_header().find("smc_surface_m_s2"), std::string::npos);
  EXPECT_EQ(a.summary.first_fault, 0u);  // the service's monitor saw nothing to stop
}

// The study runs the service's loop with its fault monitor observing: a lambda far beyond the
// stable range limit-cycles, the monitor names it (the run itself goes on, to be measured).
TEST(Runner, SaysWhichFaultTheServiceWouldHaveRaised) {
  Scenario s;
  s.smc.lambda_rad_s = 2.0 * std::numbers::pi * 150.0;
  const RunResult r = run_scenario(s, false);
  EXPECT_TRUE(r.summary.unstable);
  EXPECT_NE(r.summary.first_fault & service::bit(service::Fault::kSustainedOscillation), 0u);
  EXPECT_GT(r.summary.first_fault_time_s, s.demand.start_time_s);
  EXPECT_LT(r.summary.first_fault_time_s, s.duration_s);
}

}  // namespace
}  // namespace isa::sim
