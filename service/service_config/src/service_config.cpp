#include "isa/service/service_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "isa/config/yaml_loader.hpp"
#include "isa/idl/ranges.hpp"
#include "isa/plant/parameter_file.hpp"

namespace isa::service {
namespace {

using config::FieldVisitor;
using config::format_number;
using config::Word;

void section(FieldVisitor& v, std::string_view name, auto&& body) {
  v.begin_section(name);
  body();
  v.end_section();
}

constexpr std::array<Word<BackendKind>, 2> kBackendWords{
    {{"simulated", BackendKind::kSimulated}, {"hardware", BackendKind::kHardware}}};
using supervision::SafeState;
constexpr std::array<Word<SafeState>, 3> kSafeStateWords{{{"hold", SafeState::kHold},
                                                          {"valve_null", SafeState::kNull},
                                                          {"retract", SafeState::kRetract}}};
constexpr std::array<Word<rt::LatePolicy>, 2> kLatePolicyWords{
    {{"catch_up", rt::LatePolicy::kCatchUp}, {"skip", rt::LatePolicy::kSkip}}};
constexpr std::array<Word<control::ControllerKind>, 2> kControllerWords{
    {{"sliding_mode", control::ControllerKind::kSlidingMode},
     {"linear", control::ControllerKind::kLinear}}};
constexpr std::array<Word<control::DemandSource>, 3> kDemandSourceWords{
    {{"raw", control::DemandSource::kRaw},
     {"linear_filter", control::DemandSource::kLinearFilter},
     {"constrained_trajectory", control::DemandSource::kConstrainedTrajectory}}};

constexpr std::size_t kMaxNameLength = 32;  // Status.actuator_name is a string<32>

// Collects problems, each prefixed with the origin (the file).
class Problems {
 public:
  explicit Problems(std::string origin) : origin_(std::move(origin)) {}
  void add(const std::string& text) { list_.push_back(origin_ + ": " + text); }
  void add_all(const std::vector<std::string>& already_prefixed) {
    list_.insert(list_.end(), already_prefixed.begin(), already_prefixed.end());
  }
  const std::string& origin() const { return origin_; }
  void throw_if_any() const {
    if (!list_.empty()) throw config::ConfigError(list_);
  }

 private:
  std::string origin_;
  std::vector<std::string> list_;
};

// Runs a YamlLoader over `node` with `describe(loader)`, adding its problems to `problems`.
template <class Describe>
void load(const YAML::Node& node, const std::string& root_path, Problems& problems,
          Describe&& describe) {
  try {
    config::YamlLoader loader(node, problems.origin(), root_path);
    describe(loader);
    loader.finish();
  } catch (const config::ConfigError& e) {
    problems.add_all(e.problems());
  }
}

// Every key of an actuator entry; `plant_parameters` is the file's name as written.
void describe_actuator(ActuatorConfig& a, int& id, std::string& plant_parameters, FieldVisitor& v) {
  v.integer("id", id, {idl::ranges::kActuatorId.min, idl::ranges::kActuatorId.max});
  v.text("name", a.name);
  v.word("backend", kBackendWords, a.backend);
  v.text("plant_parameters", plant_parameters);
  v.word("safe_state", kSafeStateWords, a.safe_state);
  section(v, "tuning", [&] { a.tuning.describe(v); });
  section(v, "soft_limits", [&] { a.soft_limits.describe(v); });
  section(v, "supervision", [&] { a.supervision.describe(v); });
  section(v, "backend_link", [&] { a.backend_link.describe(v); });
}

std::string resolve_plant_path(const std::string& value, const std::string& base_dir) {
  if (value == "default") return plant::default_plant_param_path();
  const std::filesystem::path path(value);
  if (path.is_absolute() || base_dir.empty()) return path.string();
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

bool valid_name(const std::string& name) {
  return !name.empty() && name.size() <= kMaxNameLength &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '.' || c == '-';
         });
}

// `period_s`: rt.period_s, NaN if it could not be read.
ActuatorConfig load_actuator(const YAML::Node& node, std::size_t index, double period_s,
                             const std::string& base_dir, Problems& problems) {
  const std::string path = "actuators[" + std::to_string(index) + "]";
  const std::string where = path + ".";
  ActuatorConfig a;
  int id = 0;
  std::string plant_value;
  load(node, path, problems, [&](FieldVisitor& v) { describe_actuator(a, id, plant_value, v); });
  a.id = static_cast<std::uint32_t>(id);
  if (!a.name.empty() && !valid_name(a.name)) {
    problems.add(where + "name = '" + a.name + "' must be 1.." + std::to_string(kMaxNameLength) +
                 " characters of A-Z a-z 0-9 _ . -");
  }
  // Only the simulated plant has a backend so far: refused here, with everything else.
  if (a.backend != BackendKind::kSimulated) {
    problems.add(where + "backend = hardware is not supported yet (only simulated)");
  }
  bool plant_loaded = false;
  if (!plant_value.empty()) {
    a.plant_parameter_file = resolve_plant_path(plant_value, base_dir);
    try {
      a.plant = plant::load_plant_params(a.plant_parameter_file);
      plant_loaded = true;
    } catch (const config::ConfigError& e) {
      problems.add(where + "plant_parameters = '" + plant_value + "' cannot be used:");
      problems.add_all(e.problems());
    }
  }

  // Cross-field rules.
  const motion::SoftLimits& l = a.soft_limits;
  if (!(l.min_position_m < l.max_position_m)) {
    problems.add(where + "soft_limits.min_position_m = " + format_number(l.min_position_m) +
                 " must be below " + where +
                 "soft_limits.max_position_m = " + format_number(l.max_position_m));
  }
  // The simulated plant advances one control period per loop period.
  const double plant_period_s = a.plant.integration.control_period_s;
  if (plant_loaded && std::isfinite(period_s) &&
      std::abs(plant_period_s - period_s) > 1e-12 * std::max(1.0, plant_period_s)) {
    problems.add(where + "plant_parameters: integration.control_period_s = " +
                 format_number(plant_period_s) + " in " + a.plant_parameter_file +
                 " must equal rt.period_s = " + format_number(period_s));
  }
  if (plant_loaded && l.max_position_m > a.plant.geometry.stroke_m) {
    problems.add(where + "soft_limits.max_position_m = " + format_number(l.max_position_m) +
                 " must not exceed the stroke, geometry.stroke_m = " +
                 format_number(a.plant.geometry.stroke_m) + " in " + a.plant_parameter_file);
  }
  if (plant_loaded && a.supervision.min_supply_pressure_Pa >= a.plant.fluid.supply_pressure_Pa) {
    problems.add(where + "supervision.min_supply_pressure_Pa = " +
                 format_number(a.supervision.min_supply_pressure_Pa) +
                 " must be below fluid.supply_pressure_Pa = " +
                 format_number(a.plant.fluid.supply_pressure_Pa) + " in " + a.plant_parameter_file);
  }
  // A stale time shorter than two encoder samples would trip between healthy samples (or on
  // one late cycle).
  const double stale_s = a.supervision.position_stale_time_s;
  if (plant_loaded && stale_s != 0.0 && stale_s < 2.0 / a.plant.sensors.position_rate_hz) {
    problems.add(where + "supervision.position_stale_time_s = " + format_number(stale_s) +
                 " must be 0 (off) or at least two encoder sample periods, 2 / "
                 "sensors.position_rate_hz = " +
                 format_number(2.0 / a.plant.sensors.position_rate_hz) + " s in " +
                 a.plant_parameter_file);
  }
  if (a.supervision.quick_stop_deceleration_m_s2 < a.supervision.stop_deceleration_m_s2) {
    problems.add(where + "supervision.quick_stop_deceleration_m_s2 = " +
                 format_number(a.supervision.quick_stop_deceleration_m_s2) + " must not be below " +
                 where + "supervision.stop_deceleration_m_s2 = " +
                 format_number(a.supervision.stop_deceleration_m_s2));
  }
  return a;
}

}  // namespace

void InitialTuning::describe(FieldVisitor& v) {
  v.word("controller", kControllerWords, controller);
  v.word("demand_source", kDemandSourceWords, demand_source);
  v.number("lambda_max_rad_s", lambda_max_rad_s, {1e-3, idl::ranges::kSmcLambda_rad_s.max});
  section(v, "smc", [&] { smc.describe(v); });
  section(v, "linear", [&] { linear.describe(v); });
}

void DdsOptions::describe(FieldVisitor& v) {
  v.integer("domain_id", domain_id, {0.0, 232.0});
  v.flag("publish_v1", publish_v1);
}

void RtOptions::describe(FieldVisitor& v) {
  v.number("period_s", period_s, {20e-6, 10e-3});
  v.integer("telemetry_decimation", telemetry_decimation, {1.0, 1000.0});
  v.integer("priority", priority, {0.0, 99.0});
  v.integer("cpu", cpu, {-1.0, 1023.0});
  v.flag("lock_memory", lock_memory);
  v.integer("max_consecutive_late_cycles", max_consecutive_late_cycles, {0.0, 1e6});
  v.word("late_policy", kLatePolicyWords, late_policy);
  v.number("max_stall_s", max_stall_s, {1e-3, 1.0});
}

namespace {

ServiceConfig parse(const YAML::Node& root, const std::string& origin,
                    const std::string& base_dir) {
  Problems problems(origin);
  ServiceConfig c;
  // Unknown until read: the actuators' checks against it skip a period that was not read.
  c.rt.period_s = std::numeric_limits<double>::quiet_NaN();
  YAML::Node actuators;
  load(root, "", problems, [&](config::YamlLoader& loader) {
    section(loader, "dds", [&] { c.dds.describe(loader); });
    section(loader, "rt", [&] { c.rt.describe(loader); });
    actuators = loader.list("actuators", "actuators");
  });

  std::set<std::uint32_t> ids;
  std::set<std::string> names;
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    c.actuators.push_back(load_actuator(actuators[i], i, c.rt.period_s, base_dir, problems));
    const ActuatorConfig& a = c.actuators.back();
    const std::string where = "actuators[" + std::to_string(i) + "].";
    if (a.id != 0 && !ids.insert(a.id).second) {
      problems.add(where + "id = " + std::to_string(a.id) + " is used by another actuator");
    }
    if (!a.name.empty() && !names.insert(a.name).second) {
      problems.add(where + "name = '" + a.name + "' is used by another actuator");
    }
  }
  problems.throw_if_any();
  return c;
}

}  // namespace

ServiceConfig parse_service_config(const std::string& yaml, const std::string& origin,
                                   const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw config::ConfigError({origin + ": not valid YAML: " + e.what()});
  }
  return parse(root, origin, base_dir);
}

ServiceConfig load_service_config(const std::string& path) {
  // A missing or unparsable file is a ConfigError naming it.
  return parse(config::load_yaml_file(path), path,
               std::filesystem::path(path).parent_path().string());
}

}  // namespace isa::service
