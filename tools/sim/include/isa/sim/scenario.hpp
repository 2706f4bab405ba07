// One closed-loop simulation run: the plant (parameter file plus overrides), the sensor
// model, the controller with its own nominal model and tuning, the demand and the duration.
// A scenario describes its fields once through a FieldVisitor (strict YAML loading,
// validation and the default listing share it): numbers with their ranges and the named
// choices (kinds) with their words; only the plant parameter file's name is read apart.
// Not real-time.
#pragma once

#include <string>
#include <vector>

#include "isa/config/field_visitor.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/smc_tuning.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/control/trajectory_generator.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::sim {

enum class ControllerChoice { kSlidingMode, kLinear };
// kIdeal: the Table 4 channels at 10 kHz, exact (no quantisation, noise or range limits);
// still no velocity or acceleration channel. kTable4: the Table 4 model with seeded noise.
enum class SensorChoice { kIdeal, kTable4 };
enum class DemandKind { kStep, kRamp, kSine, kSteppedSine };
// How a step or ramp reaches the controller: raw (derivatives zero), through four equal
// poles (LinearDemandFilter at pole_hz, exact derivatives), or through the constrained
// trajectory generator with its series filter. Sines are always analytic (exact derivatives).
enum class Shaping { kRaw, kFourPole, kTrajectory };

const char* to_string(ControllerChoice choice);
const char* to_string(SensorChoice choice);
const char* to_string(DemandKind kind);
const char* to_string(Shaping shaping);

// Plant-only overrides: the controller keeps its nominal model. 0 keeps the file's value.
struct PlantOverrides {
  double mass_kg = 0.0;
  double bulk_modulus_Pa = 0.0;
  double compliance_stiffness_N_m = 0.0;  // > 0 enables the series compliance (Sec. 6)
  double compliance_damping_N_s_m = 0.0;  // > 0 replaces the file's compliance damping
  double valve_delay_s = 0.0;             // > 0 replaces the file's valve delay (tau)
  void describe(config::FieldVisitor& v);
};

// The controller's nominal model: the parameter file's plant unless these change it.
struct NominalOverrides {
  double mass_kg = 0.0;
  double bulk_modulus_Pa = 0.0;
  void describe(config::FieldVisitor& v);
};

struct DemandSpec {
  DemandKind kind = DemandKind::kStep;
  Shaping shaping = Shaping::kFourPole;
  double start_time_s = 0.01;  // step, ramp and sine begin here
  double amplitude_m = 0.004;  // step size, ramp travel, sine amplitude
  double pole_hz = 100.0;      // four-pole shaping
  double ramp_velocity_m_s = 0.05;
  double frequency_hz = 10.0;  // sine
  // Stepped sine: log-spaced frequencies, each held for settle + measure whole cycles (and at
  // least the minimum times), starting from the start position at zero phase.
  double sweep_min_hz = 5.0;
  double sweep_max_hz = 100.0;
  int sweep_points = 16;
  int settle_cycles = 3;
  int measure_cycles = 4;
  double settle_min_s = 0.04;
  double measure_min_s = 0.05;
  control::ConstrainedTrajectoryGenerator::Params trajectory;
  void describe(config::FieldVisitor& v);
  std::vector<double> sweep_frequencies_hz() const;
};

struct Scenario {
  std::string plant_params_file;  // empty: the default parameter file
  PlantOverrides plant;
  SensorChoice sensors = SensorChoice::kTable4;
  ControllerChoice controller = ControllerChoice::kSlidingMode;
  NominalOverrides nominal;
  control::SmcTuning smc;
  control::LinearTuning linear;
  control::StateEstimator::Params estimator;
  DemandSpec demand;
  double start_position_m = 0.048;
  double duration_s = 0.3;  // ignored by a stepped sine (its segments set the length)
  // Trace columns in the CSV every `csv_decimation` periods (1: every 100 us period).
  int csv_decimation = 1;

  // Every field but plant_params_file: numbers with their ranges, choices with their words.
  void describe(config::FieldVisitor& v);
  // Throws config::ConfigError naming every bad field.
  void validate() const;
  // The total simulated time (a stepped sine's is the sum of its segments).
  double total_duration_s() const;
};

// Loads a scenario file strictly: unknown keys (typos), a key given twice, a wrong type, a
// non-finite or out-of-range value and an unknown kind are errors naming the key, the value
// and what is allowed, all reported at once (config::ConfigError). Keys may be omitted: they
// keep the defaults that `isa-sim run --print-scenario` lists.
Scenario load_scenario(const std::string& path);
// Same, from YAML text (`origin` names it in messages).
Scenario parse_scenario(const std::string& yaml_text, const std::string& origin);
// The scenario as YAML (every key), e.g. to start a file from the defaults.
std::string to_yaml(const Scenario& scenario);

// The plant parameters the scenario runs (file + overrides + sensor choice) and the
// controller's nominal parameters (file + nominal overrides, never the plant overrides).
plant::PlantParams plant_params(const Scenario& scenario);
plant::PlantParams nominal_params(const Scenario& scenario);

}  // namespace isa::sim
