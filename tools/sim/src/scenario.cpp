#include "isa/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <span>
#include <sstream>
#include <string_view>
#include <utility>

#include "isa/config/yaml_loader.hpp"
#include "isa/plant/parameter_file.hpp"

namespace isa::sim {
namespace {

using config::FieldVisitor;
using config::Range;

void section(FieldVisitor& v, std::string_view name, auto&& body) {
  v.begin_section(name);
  body();
  v.end_section();
}

using config::Word;

constexpr std::array<Word<ControllerChoice>, 2> kControllerWords{
    {{"smc", ControllerChoice::kSlidingMode}, {"linear", ControllerChoice::kLinear}}};
constexpr std::array<Word<SensorChoice>, 2> kSensorWords{
    {{"ideal", SensorChoice::kIdeal}, {"table4", SensorChoice::kTable4}}};
constexpr std::array<Word<DemandKind>, 4> kDemandWords{
    {{"step", DemandKind::kStep},
     {"ramp", DemandKind::kRamp},
     {"sine", DemandKind::kSine},
     {"stepped_sine", DemandKind::kSteppedSine}}};
constexpr std::array<Word<Shaping>, 3> kShapingWords{{{"raw", Shaping::kRaw},
                                                      {"four_pole", Shaping::kFourPole},
                                                      {"trajectory", Shaping::kTrajectory}}};

template <typename Enum, std::size_t N>
const char* word_of(const std::array<Word<Enum>, N>& words, Enum value) {
  for (const auto& w : words) {
    if (w.value == value) return w.word.data();  // the words are literals: terminated
  }
  return "?";
}

// Writes the described fields into a YAML map (the defaults the loader merges a file onto).
class YamlWriter final : public FieldVisitor {
 public:
  explicit YamlWriter(YAML::Node root) { stack_.push_back(root); }
  void begin_section(std::string_view name) override {
    YAML::Node child = stack_.back()[std::string(name)];
    child = YAML::Node(YAML::NodeType::Map);
    stack_.push_back(stack_.back()[std::string(name)]);
  }
  void end_section() override { stack_.pop_back(); }
  void number(std::string_view name, double& value, Range) override {
    stack_.back()[std::string(name)] = config::format_number(value);
  }
  void integer(std::string_view name, int& value, Range) override {
    stack_.back()[std::string(name)] = value;
  }
  void flag(std::string_view name, bool& value) override {
    stack_.back()[std::string(name)] = value;
  }
  void text(std::string_view name, std::string& value) override {
    stack_.back()[std::string(name)] = value;
  }
  void one_of(std::string_view name, std::size_t& index,
              std::span<const std::string_view> words) override {
    stack_.back()[std::string(name)] = std::string(words[index]);
  }

 private:
  std::vector<YAML::Node> stack_;
};

// Copies `user` onto `merged` key by key (maps recursively), reporting keys given twice.
void merge(YAML::Node merged, const YAML::Node& user, const std::string& path,
           const std::string& origin, std::vector<std::string>& problems) {
  std::vector<std::string> names;
  for (const auto& entry : user) {
    if (!entry.first.IsScalar()) continue;  // the loader reports it
    const std::string name = entry.first.Scalar();
    const std::string full = path.empty() ? name : path + "." + name;
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      problems.push_back(origin + ": " + full + " is given more than once");
      continue;
    }
    names.push_back(name);
    YAML::Node target = merged[name];
    if (target.IsDefined() && target.IsMap() && entry.second.IsMap()) {
      merge(target, entry.second, full, origin, problems);
    } else {
      merged[name] = YAML::Clone(entry.second);
    }
  }
}

void collect(std::vector<std::string>& problems, auto&& check) {
  try {
    check();
  } catch (const config::ConfigError& e) {
    problems.insert(problems.end(), e.problems().begin(), e.problems().end());
  }
}

}  // namespace

const char* to_string(ControllerChoice choice) {
  return word_of(kControllerWords, choice);
}
const char* to_string(SensorChoice choice) {
  return word_of(kSensorWords, choice);
}
const char* to_string(DemandKind kind) {
  return word_of(kDemandWords, kind);
}
const char* to_string(Shaping shaping) {
  return word_of(kShapingWords, shaping);
}

void PlantOverrides::describe(FieldVisitor& v) {
  v.number("mass_kg", mass_kg, {0.0, 1e4});
  v.number("bulk_modulus_Pa", bulk_modulus_Pa, {0.0, 1e11});
  v.number("compliance_stiffness_N_m", compliance_stiffness_N_m, {0.0, 1e11});
  v.number("compliance_damping_N_s_m", compliance_damping_N_s_m, {0.0, 1e9});
  v.number("valve_delay_s", valve_delay_s, {0.0, 5e-3});
}

void NominalOverrides::describe(FieldVisitor& v) {
  v.number("mass_kg", mass_kg, {0.0, 1e4});
  v.number("bulk_modulus_Pa", bulk_modulus_Pa, {0.0, 1e11});
}

void DemandSpec::describe(FieldVisitor& v) {
  v.word("kind", kDemandWords, kind);
  v.word("shaping", kShapingWords, shaping);
  v.number("start_time_s", start_time_s, {0.0, 100.0});
  v.number("amplitude_m", amplitude_m, {-0.1, 0.1});
  v.number("pole_hz", pole_hz, {0.1, 5000.0});
  v.number("ramp_velocity_m_s", ramp_velocity_m_s, {1e-6, 10.0});
  v.number("frequency_hz", frequency_hz, {0.01, 1000.0});
  v.number("sweep_min_hz", sweep_min_hz, {0.01, 1000.0});
  v.number("sweep_max_hz", sweep_max_hz, {0.01, 1000.0});
  v.integer("sweep_points", sweep_points, {1, 200});
  v.integer("settle_cycles", settle_cycles, {0, 1000});
  v.integer("measure_cycles", measure_cycles, {1, 1000});
  v.number("settle_min_s", settle_min_s, {0.0, 10.0});
  v.number("measure_min_s", measure_min_s, {0.0, 10.0});
  section(v, "trajectory", [&] { trajectory.describe(v); });
}

std::vector<double> DemandSpec::sweep_frequencies_hz() const {
  std::vector<double> f;
  if (sweep_points <= 1) return {sweep_min_hz};
  const double ratio = std::log(sweep_max_hz / sweep_min_hz) / (sweep_points - 1);
  for (int i = 0; i < sweep_points; ++i) f.push_back(sweep_min_hz * std::exp(ratio * i));
  return f;
}

void Scenario::describe(FieldVisitor& v) {
  v.number("start_position_m", start_position_m, {0.0, 0.1});
  v.number("duration_s", duration_s, {1e-3, 1e3});
  v.integer("csv_decimation", csv_decimation, {1, 100000});
  v.word("sensors", kSensorWords, sensors);
  section(v, "plant", [&] { plant.describe(v); });
  section(v, "controller", [&] {
    v.word("kind", kControllerWords, controller);
    section(v, "nominal", [&] { nominal.describe(v); });
    section(v, "smc", [&] { smc.describe(v); });
    section(v, "linear", [&] { linear.describe(v); });
    section(v, "estimator", [&] { estimator.describe(v); });
  });
  section(v, "demand", [&] { demand.describe(v); });
}

void Scenario::validate() const {
  std::vector<std::string> problems;
  collect(problems, [&] {
    Scenario copy = *this;
    config::RangeValidator validator("scenario");
    copy.describe(validator);
    validator.throw_if_problems();
  });
  collect(problems, [&] { smc.validate(); });
  collect(problems, [&] { linear.validate(); });
  collect(problems, [&] { estimator.validate(); });
  collect(problems, [&] { demand.trajectory.validate(); });
  if (demand.kind == DemandKind::kSteppedSine && !(demand.sweep_min_hz < demand.sweep_max_hz)) {
    problems.push_back(
        "scenario: demand.sweep_min_hz = " + config::format_number(demand.sweep_min_hz) +
        " must be below demand.sweep_max_hz = " + config::format_number(demand.sweep_max_hz));
  }
  const double end = demand.kind == DemandKind::kSine || demand.kind == DemandKind::kSteppedSine
                         ? start_position_m + std::abs(demand.amplitude_m)
                         : start_position_m + demand.amplitude_m;
  const double low = demand.kind == DemandKind::kSine || demand.kind == DemandKind::kSteppedSine
                         ? start_position_m - std::abs(demand.amplitude_m)
                         : std::min(start_position_m, end);
  if (low < 0.0 || std::max(end, start_position_m) > 0.1) {
    problems.push_back("scenario: start_position_m = " + config::format_number(start_position_m) +
                       " with demand.amplitude_m = " + config::format_number(demand.amplitude_m) +
                       " leaves the stroke [0, 0.1]");
  }
  if (!problems.empty()) throw config::ConfigError(problems);
}

double Scenario::total_duration_s() const {
  if (demand.kind != DemandKind::kSteppedSine) return duration_s;
  double total = demand.start_time_s;
  for (double f : demand.sweep_frequencies_hz()) {
    const double cycle = 1.0 / f;
    const double settle = std::max(demand.settle_cycles,
                                   static_cast<int>(std::ceil(demand.settle_min_s * f - 1e-9))) *
                          cycle;
    const double measure = std::max(demand.measure_cycles,
                                    static_cast<int>(std::ceil(demand.measure_min_s * f - 1e-9))) *
                           cycle;
    total += settle + measure;
  }
  return total;
}

std::string to_yaml(const Scenario& scenario) {
  Scenario copy = scenario;
  YAML::Node root(YAML::NodeType::Map);
  root["plant_params_file"] = copy.plant_params_file;
  YamlWriter writer(root);
  copy.describe(writer);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& origin) {
  YAML::Node user;
  try {
    user = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw config::ConfigError({origin + ": not valid YAML: " + e.what()});
  }
  if (user.IsNull()) user = YAML::Node(YAML::NodeType::Map);
  if (!user.IsMap()) throw config::ConfigError({origin + ": expected a map of keys at the top"});
  user = YAML::Clone(user);
  Scenario scenario;
  std::vector<std::string> problems;
  // The file name is the one field outside the description: empty means the default file,
  // which the loader's texts (never empty) cannot say. Taken out before the described pass.
  if (user["plant_params_file"].IsDefined()) {
    if (user["plant_params_file"].IsScalar()) {
      scenario.plant_params_file = user["plant_params_file"].Scalar();
    } else {
      problems.push_back(origin + ": plant_params_file must be a file name");
    }
    user.remove("plant_params_file");
  }
  // Defaults for every described key, the file's keys merged on top; the strict loader then
  // reports unknown keys, wrong types, ranges and words that are not listed.
  YAML::Node merged(YAML::NodeType::Map);
  {
    Scenario defaults = scenario;
    YamlWriter writer(merged);
    defaults.describe(writer);
  }
  merge(merged, user, "", origin, problems);
  collect(problems, [&] {
    config::YamlLoader loader(merged, origin);
    scenario.describe(loader);
    loader.finish();
  });
  if (problems.empty()) collect(problems, [&] { scenario.validate(); });
  if (!problems.empty()) throw config::ConfigError(problems);
  return scenario;
}

Scenario load_scenario(const std::string& path) {
  config::load_yaml_file(path);  // a missing or unparsable file: an error naming it
  // Parsed again from the text, so keys given twice are still visible to the merge.
  std::ifstream file(path, std::ios::binary);
  if (!file) throw config::ConfigError({path + ": cannot open the file"});
  std::ostringstream text;
  text << file.rdbuf();
  return parse_scenario(text.str(), path);
}

plant::PlantParams plant_params(const Scenario& s) {
  plant::PlantParams p = s.plant_params_file.empty()
                             ? plant::load_plant_params(plant::default_plant_param_path())
                             : plant::load_plant_params(s.plant_params_file);
  if (s.plant.mass_kg > 0.0) p.load.mass_kg = s.plant.mass_kg;
  if (s.plant.bulk_modulus_Pa > 0.0) p.fluid.bulk_modulus_Pa = s.plant.bulk_modulus_Pa;
  if (s.plant.compliance_stiffness_N_m > 0.0) {
    p.load.compliance.enabled = true;
    p.load.compliance.stiffness_N_m = s.plant.compliance_stiffness_N_m;
  }
  if (s.plant.compliance_damping_N_s_m > 0.0) {
    p.load.compliance.damping_N_s_m = s.plant.compliance_damping_N_s_m;
  }
  if (s.plant.valve_delay_s > 0.0) p.valve.delay_s = s.plant.valve_delay_s;
  if (s.sensors == SensorChoice::kIdeal) {
    p.sensors.ideal = true;
  } else {
    p.sensors.ideal = false;
    p.sensors.noise_enabled = true;
  }
  return p;
}

plant::PlantParams nominal_params(const Scenario& s) {
  plant::PlantParams p = s.plant_params_file.empty()
                             ? plant::load_plant_params(plant::default_plant_param_path())
                             : plant::load_plant_params(s.plant_params_file);
  if (s.nominal.mass_kg > 0.0) p.load.mass_kg = s.nominal.mass_kg;
  if (s.nominal.bulk_modulus_Pa > 0.0) p.fluid.bulk_modulus_Pa = s.nominal.bulk_modulus_Pa;
  p.load.compliance.enabled = false;  // the controller's model knows nothing of the rig
  return p;
}

}  // namespace isa::sim
