// The study's experiments as data: which runs (a table of experiments, each a demand form,
// an optional varied parameter with its values, and the setups it runs on) and which
// stability boundaries are searched. Building the scenarios from the table is the only code
// here; running them is execution.hpp's job. Not real-time.
#pragma once

#include <string>
#include <vector>

#include "isa/control/smc_tuning.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/sim/scenario.hpp"

namespace isa::sim::study {

// A controller/plant variant beside the baseline (the paper's piecewise inversion, the
// parameter file's valve delay): the study's "beyond the paper" comparison, the inversions
// (gain_inversion.hpp) at the file's delay and at the reference's 0.3 ms.
struct Variant {
  std::string name;            // "baseline" for the first
  std::string description;     // for the report
  double valve_delay_s = 0.0;  // the plant's valve delay
  control::GainInversionKind inversion = control::GainInversionKind::kPiecewise;
};

struct Setup {
  ControllerChoice controller = ControllerChoice::kSlidingMode;
  SensorChoice sensors = SensorChoice::kTable4;
  bool rig = false;                // the Sec. 6 series compliance
  bool mass_adaptation = true;     // the estimator as shipped (the rig: always off)
  double rig_damping_N_s_m = 0.0;  // 0: the parameter file's compliance damping
  int variant = 0;                 // index into variants(); 0: the baseline
  bool incremental_kv = false;     // the linear design's Kv option (linear_controller.hpp)
  bool operator==(const Setup&) const = default;
};

// How the demand reaches the controller. Steps start at 48 mm (4 mm) or 35 mm (30 mm).
enum class Form {
  kStep,                // 4 mm through four poles at 100 Hz
  kRawStep,             // 4 mm raw
  kSweep,               // 1 mm stepped sine, 4-120 Hz
  kStep30mmRaw,         // 30 mm raw
  kStep30mmFourPole,    // 30 mm through four poles at 10 Hz
  kStep30mmTrajectory,  // 30 mm through the constrained trajectory generator
};

// The parameter an experiment varies.
enum class Vary { kNone, kEta, kLambdaHz, kMassKg, kBulkFactor };

struct Experiment {
  std::string item;  // CSV file name and summary key
  Form form;
  Vary vary = Vary::kNone;
  std::vector<double> full, quick;  // values of `vary`; empty: one run (parameter 0)
  std::vector<Setup> setups{};
  // Label of each run: "<controller>/<sensors>", or "<label_prefix>/<sensors>" if set, or
  // the variant's name for the variant comparison (items "variants_*").
  std::string label_prefix{};
  bool trace = true;  // keep the trace for the CSVs
};

enum class Limit { kMassLow, kMassHigh, kLambda };
const char* to_string(Limit limit);

struct Search {
  Limit what;
  Setup setup;
};

// What every scenario starts from.
struct Context {
  std::string plant_params_file;  // as the user gave it (empty: the default)
  plant::PlantParams nominal;     // that file, loaded
  bool quick = false;
};

std::vector<Variant> variants(const Context& context);
std::vector<Experiment> experiments(const Context& context);
std::vector<Search> searches(const Context& context);

const char* key(ControllerChoice controller);
const char* key(SensorChoice sensors);
std::string label(const Experiment& experiment, const Setup& setup, const Context& context);

// One run of the table.
struct Job {
  std::string item, label;
  double parameter = 0.0;
  Setup setup;
  Scenario scenario;
  bool trace = true;
};
std::vector<Job> jobs(const std::vector<Experiment>& table, const Context& context);

// The scenario of `setup` with demand `form`, and of a boundary search at `value`.
Scenario scenario(const Context& context, const Setup& setup, Form form);
Scenario search_scenario(const Context& context, const Search& search, double value);

// The grid a search walks outwards from nominal, and the bisection tolerance.
std::vector<double> search_grid(const Context& context, Limit what);
double search_tolerance(const Context& context, Limit what);

// Sec. 6's rig damping sensitivity: 5x the file's assumed compliance damping.
inline constexpr double kRigDampingSensitivity_N_s_m = 1e4;
// The reference's valve delay (shared/reference/isa-parameters.md), beside the file's.
inline constexpr double kReferenceValveDelay_s = 0.3e-3;

}  // namespace isa::sim::study
