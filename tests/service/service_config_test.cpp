// The service configuration file: the sample loads, and bad input is reported with the key,
// the value and what is allowed, every problem at once.
#include "isa/service/service_config.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "isa/service/closed_loop_params.hpp"

namespace isa::service {
namespace {

const std::string kConfigDir = ISA_SOURCE_DIR "/service/service_config";
const std::string kSamplePath = kConfigDir + "/isa-service.yaml";

std::string sample_text() {
  std::ifstream file(kSamplePath);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// The sample with the first occurrence of `from` replaced by `to` (which must be present).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = sample_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not in the sample: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The problems reported for `yaml`, one per line ("" if it loads).
std::string problems_of(const std::string& yaml) {
  try {
    parse_service_config(yaml, "test.yaml", kConfigDir);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_PROBLEM(yaml, text)                                             \
  do {                                                                         \
    const std::string problems = problems_of(yaml);                            \
    EXPECT_NE(problems.find(text), std::string::npos) << "got:\n" << problems; \
  } while (false)

TEST(ServiceConfig, SampleFileLoads) {
  const ServiceConfig c = load_service_config(kSamplePath);
  EXPECT_EQ(c.dds.domain_id, 0);
  EXPECT_EQ(c.rt.period_s, 100e-6);
  EXPECT_EQ(c.rt.telemetry_decimation, 10);
  EXPECT_EQ(c.rt.late_policy, rt::LatePolicy::kCatchUp);
  EXPECT_EQ(c.rt.max_stall_s, 0.01);
  ASSERT_EQ(c.actuators.size(), 1u);
  const ActuatorConfig& a = c.actuators[0];
  EXPECT_EQ(a.id, 1u);
  EXPECT_EQ(a.name, "rig");
  EXPECT_EQ(a.backend, BackendKind::kSimulated);
  EXPECT_EQ(a.safe_state, supervision::SafeState::kHold);
  EXPECT_EQ(a.tuning.controller, control::ControllerKind::kSlidingMode);
  EXPECT_EQ(a.tuning.demand_source, control::DemandSource::kConstrainedTrajectory);
  EXPECT_NEAR(a.tuning.smc.lambda_rad_s, 2.0 * M_PI * 45.0, 1e-9);
  EXPECT_TRUE(a.tuning.linear.dual_gain_compensation);
  EXPECT_EQ(a.soft_limits.max_position_m, 0.095);
  EXPECT_EQ(a.supervision.setpoint_timeout_s, 0.05);
  EXPECT_FALSE(a.plant_parameter_file.empty());
  EXPECT_EQ(a.plant.geometry.stroke_m, 0.100);  // the plant file was loaded
}

TEST(ServiceConfig, SmcInversionIsAListedWord) {
  EXPECT_EQ(load_service_config(kSamplePath).actuators.at(0).tuning.smc.inversion,
            control::GainInversionKind::kPiecewise);
  const ServiceConfig exact = parse_service_config(
      edited("inversion: piecewise", "inversion: exact"), "test.yaml", kConfigDir);
  EXPECT_EQ(exact.actuators.at(0).tuning.smc.inversion, control::GainInversionKind::kExact);
  EXPECT_EQ(problems_of(edited("inversion: piecewise", "inversion: exact")), "");
  EXPECT_PROBLEM(edited("inversion: piecewise", "inversion: newton"),
                 "test.yaml: actuators[0].tuning.smc.inversion = 'newton' is not one of: "
                 "piecewise, exact");
  EXPECT_PROBLEM(edited("inversion: piecewise", "inversion: 1"),
                 "actuators[0].tuning.smc.inversion = '1' is not one of: piecewise, exact");
  EXPECT_PROBLEM(edited("        inversion: piecewise", ""),
                 "actuators[0].tuning.smc.inversion is missing (expected one of: piecewise, "
                 "exact)");
}

TEST(ServiceConfig, TextAndFileGiveTheSame) {
  const ServiceConfig c = parse_service_config(sample_text(), "sample", kConfigDir);
  EXPECT_EQ(c.actuators.at(0).plant_parameter_file,
            load_service_config(kSamplePath).actuators.at(0).plant_parameter_file);
}

TEST(ServiceConfig, OutOfRangeNamesKeyValueAndRange) {
  EXPECT_PROBLEM(edited("lambda_rad_s: 282.7433388230814", "lambda_rad_s: 5000"),
                 "test.yaml: actuators[0].tuning.smc.lambda_rad_s = 5000 is outside the "
                 "allowed range [0.001, 942.4777960769379]");
  EXPECT_PROBLEM(edited("domain_id: 0", "domain_id: 233"),
                 "dds.domain_id = 233 is outside the allowed range [0, 232]");
  EXPECT_PROBLEM(edited("period_s: 100.0e-6", "period_s: 1.0"), "rt.period_s = 1 is outside");
  EXPECT_PROBLEM(edited("max_stall_s: 0.01", "max_stall_s: 2"),
                 "rt.max_stall_s = 2 is outside the allowed range [0.001, 1]");
  EXPECT_PROBLEM(edited("  max_stall_s: 0.01", ""), "rt.max_stall_s is missing");
  EXPECT_PROBLEM(edited("setpoint_timeout_s: 0.05", "setpoint_timeout_s: 0"),
                 "supervision.setpoint_timeout_s = 0 is outside the allowed range [0.001, 10]");
}

TEST(ServiceConfig, NonFiniteAndNonNumbersAreRejected) {
  EXPECT_PROBLEM(edited("eta_m_s3: 500.0", "eta_m_s3: .nan"),
                 "tuning.smc.eta_m_s3 = .nan is not finite");
  EXPECT_PROBLEM(edited("gain_bound: 1.48", "gain_bound: .inf"), "gain_bound = .inf is not finite");
  EXPECT_PROBLEM(edited("priority: 80", "priority: high"), "rt.priority = 'high' is not a number");
  EXPECT_PROBLEM(edited("- id: 1", "- id: 1.5"), "id = 1.5 must be a whole number");
  EXPECT_PROBLEM(edited("- id: 1", "- id: 0"), "id = 0 is outside the allowed range");
}

TEST(ServiceConfig, UnknownKeysAreTypos) {
  EXPECT_PROBLEM(edited("setpoint_timeout_s:", "setpoint_timout_s:"),
                 "actuators[0].supervision.setpoint_timout_s is not a known key");
  EXPECT_PROBLEM(edited("dds:\n", "dds:\n  colour: blue\n"), "dds.colour is not a known key");
  EXPECT_PROBLEM(edited("    safe_state: hold", "    safe_state: hold\n    speed: 3"),
                 "actuators[0].speed is not a known key");
}

TEST(ServiceConfig, MissingKeysAreNamed) {
  EXPECT_PROBLEM(edited("        g_factor: 0.32\n", ""),
                 "actuators[0].tuning.smc.g_factor is missing (expected a number in [0, 10])");
  EXPECT_PROBLEM(edited("    name: rig", ""), "actuators[0].name is missing");
  EXPECT_PROBLEM(edited("  late_policy: catch_up", ""),
                 "rt.late_policy is missing (expected one of: catch_up, skip)");
  EXPECT_PROBLEM("dds:\n  domain_id: 1\nrt:\n  period_s: 1e-4\n", "actuators is missing");
}

TEST(ServiceConfig, WordsMustBeListed) {
  EXPECT_PROBLEM(edited("backend: simulated", "backend: simulted"),
                 "actuators[0].backend = 'simulted' is not one of: simulated, hardware");
  EXPECT_PROBLEM(edited("safe_state: hold", "safe_state: park"),
                 "actuators[0].safe_state = 'park' is not one of: hold, valve_null, retract");
  EXPECT_PROBLEM(edited("controller: sliding_mode", "controller: pid"),
                 "actuators[0].tuning.controller = 'pid' is not one of: sliding_mode, linear");
  EXPECT_PROBLEM(edited("demand_source: constrained_trajectory", "demand_source: 2"),
                 "tuning.demand_source = '2' is not one of: raw, linear_filter, "
                 "constrained_trajectory");
  EXPECT_PROBLEM(edited("late_policy: catch_up", "late_policy: never"),
                 "rt.late_policy = 'never' is not one of: catch_up, skip");
  EXPECT_PROBLEM(edited("name: rig", "name: \"left knee\""),
                 "actuators[0].name = 'left knee' must be 1..32 characters");
  EXPECT_PROBLEM(edited("name: rig", "name: " + std::string(33, 'a')), "must be 1..32");
}

TEST(ServiceConfig, CrossFieldRules) {
  EXPECT_PROBLEM(edited("min_position_m: 0.005", "min_position_m: 0.095"),
                 "actuators[0].soft_limits.min_position_m = 0.095 must be below "
                 "actuators[0].soft_limits.max_position_m = 0.095");
  EXPECT_PROBLEM(edited("max_position_m: 0.095", "max_position_m: 0.15"),
                 "soft_limits.max_position_m = 0.15 must not exceed the stroke, "
                 "geometry.stroke_m = 0.1");
  EXPECT_PROBLEM(edited("min_supply_pressure_Pa: 50.0e5", "min_supply_pressure_Pa: 250.0e5"),
                 "supervision.min_supply_pressure_Pa = 2.5e+07 must be below "
                 "fluid.supply_pressure_Pa = 2e+07");
  EXPECT_PROBLEM(edited("quick_stop_deceleration_m_s2: 20.0", "quick_stop_deceleration_m_s2: 1.0"),
                 "quick_stop_deceleration_m_s2 = 1 must not be below");
}

TEST(ServiceConfig, IdsAndNamesAreUnique) {
  std::string text = sample_text();
  const std::string list = text.substr(text.find("  - id: 1"));
  text += list;  // the same actuator twice
  EXPECT_PROBLEM(text, "actuators[1].id = 1 is used by another actuator");
  EXPECT_PROBLEM(text, "actuators[1].name = 'rig' is used by another actuator");
  std::string renamed = list;
  renamed.replace(renamed.find("id: 1"), 5, "id: 2");
  renamed.replace(renamed.find("name: rig"), 9, "name: rig2");
  EXPECT_EQ(problems_of(sample_text() + renamed), "");
}

TEST(ServiceConfig, PlantFileProblemsNameTheReference) {
  const std::string problems =
      problems_of(edited("plant_parameters: default", "plant_parameters: no-such-file.yaml"));
  EXPECT_NE(problems.find("actuators[0].plant_parameters = 'no-such-file.yaml' cannot be used"),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find(kConfigDir + "/no-such-file.yaml: cannot open the file"),
            std::string::npos)
      << problems;
  // A relative path is taken from the configuration file's folder.
  const ServiceConfig c = parse_service_config(
      edited("plant_parameters: default", "plant_parameters: ../../plant/config/isa-plant.yaml"),
      "test.yaml", kConfigDir);
  EXPECT_EQ(c.actuators.at(0).plant_parameter_file,
            std::string(ISA_SOURCE_DIR) + "/plant/config/isa-plant.yaml");
}

TEST(ServiceConfig, EveryProblemIsReportedAtOnce) {
  std::string text = edited("domain_id: 0", "domain_id: -1");
  text.replace(text.find("backend: simulated"), 18, "backend: sim");
  text.replace(text.find("eta_m_s3: 500.0"), 15, "eta_m_s3: -1");
  try {
    parse_service_config(text, "test.yaml", kConfigDir);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.problems().size(), 3u) << e.what();
  }
}

// Issue 10 item 17: yaml-cpp keeps both pairs of a duplicate key and operator[] returns the
// first, so a text key given twice used to load with its first value.
TEST(ServiceConfig, EveryKeyGivenTwiceIsAnError) {
  const std::pair<const char*, const char*> duplicates[] = {
      {"  late_policy: catch_up", "rt.late_policy"},
      {"    name: rig", "actuators[0].name"},
      {"    safe_state: hold", "actuators[0].safe_state"},
      {"    backend: simulated", "actuators[0].backend"},
      {"    plant_parameters: default", "actuators[0].plant_parameters"},
      {"      controller: sliding_mode", "actuators[0].tuning.controller"},
      {"      demand_source: constrained_trajectory", "actuators[0].tuning.demand_source"},
      {"  period_s: 100.0e-6", "rt.period_s"},
      {"        eta_m_s3: 500.0", "actuators[0].tuning.smc.eta_m_s3"}};
  for (const auto& [line, key] : duplicates) {
    SCOPED_TRACE(key);
    EXPECT_PROBLEM(edited(line, std::string(line) + "\n" + line),
                   std::string("test.yaml: ") + key + " is given more than once");
  }
  EXPECT_PROBLEM(sample_text() + "actuators:\n  - id: 2\n",
                 "test.yaml: actuators is given more than once");
}

// Issue 10 item 18: the plant's control period and the backend used to be checked by the
// daemon after the configuration had loaded, so they showed only once everything else was
// fixed.
TEST(ServiceConfig, ConsistencyProblemsComeWithEveryOtherProblem) {
  std::string text = edited("domain_id: 0", "domain_id: -1");
  text.replace(text.find("backend: simulated"), 18, "backend: hardware");
  text.replace(text.find("period_s: 100.0e-6"), 18, "period_s: 200.0e-6");
  text.replace(text.find("eta_m_s3: 500.0"), 15, "eta_m_s3: -1");
  const std::string problems = problems_of(text);
  EXPECT_NE(problems.find("dds.domain_id = -1 is outside"), std::string::npos) << problems;
  EXPECT_NE(problems.find("tuning.smc.eta_m_s3 = -1 is outside"), std::string::npos) << problems;
  EXPECT_NE(problems.find("test.yaml: actuators[0].backend = hardware is not supported yet"),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find("test.yaml: actuators[0].plant_parameters: "
                          "integration.control_period_s = 1e-04 in "),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find(" must equal rt.period_s = 2e-04"), std::string::npos) << problems;
  // A period that could not be read is not compared (its own problem says what is wrong).
  const std::string unread = problems_of(edited("period_s: 100.0e-6", "period_s: fast"));
  EXPECT_NE(unread.find("rt.period_s = 'fast' is not a number"), std::string::npos) << unread;
  EXPECT_EQ(unread.find("must equal rt.period_s"), std::string::npos) << unread;
}

// A map in a YAML tree: its key path ("" for the top level), the node (a handle into the
// tree) and its keys.
struct Section {
  std::string path;
  YAML::Node node;
  std::vector<std::string> keys;
};

void collect_sections(YAML::Node node, const std::string& path, std::vector<Section>& out) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      collect_sections(node[i], path + "[" + std::to_string(i) + "]", out);
    }
    return;
  }
  if (!node.IsMap()) return;
  Section section{path, node, {}};
  for (const auto& entry : node) {
    section.keys.push_back(entry.first.Scalar());
    collect_sections(entry.second, (path.empty() ? "" : path + ".") + entry.first.Scalar(), out);
  }
  out.push_back(section);
}

// Issue 10 item 19: the "known here" list named only the keys the numeric loader saw (rt
// without late_policy, four keys of an actuator, "dds, rt" at the top level). Every section
// of the sample file gets an unknown key; its message must list every key of that section.
TEST(ServiceConfig, UnknownKeyListsEveryKeyOfItsSection) {
  std::vector<Section> sample;
  collect_sections(YAML::Load(sample_text()), "", sample);
  ASSERT_GE(sample.size(), 9u);  // top, dds, rt, actuators[0] and its five sections
  for (std::size_t k = 0; k < sample.size(); ++k) {
    const std::string& path = sample[k].path;
    SCOPED_TRACE(path.empty() ? "the top level" : path);
    YAML::Node root = YAML::Load(sample_text());
    std::vector<Section> sections;
    collect_sections(root, "", sections);
    sections.at(k).node["no_such_key"] = 1;
    const std::string problems = problems_of(YAML::Dump(root));
    const std::string full = path.empty() ? "no_such_key" : path + ".no_such_key";
    const auto at = problems.find(full + " is not a known key (known here: ");
    ASSERT_NE(at, std::string::npos) << problems;
    const std::string known = problems.substr(at, problems.find(')', at) - at) + ",";
    for (const std::string& key : sample[k].keys) {
      EXPECT_NE(known.find(" " + key + ","), std::string::npos)
          << key << " is not listed: " << known;
    }
  }
}

TEST(ServiceConfig, SupervisionFieldsLoadAndAreRangeChecked) {
  const supervision::SupervisionLimits& s =
      load_service_config(kSamplePath).actuators.at(0).supervision;
  EXPECT_EQ(s.sensor_implausible_time_s, 0.01);
  EXPECT_EQ(s.sensor_stuck_time_s, 0.05);
  EXPECT_EQ(s.sensor_stuck_excitation_fraction, 0.1);
  EXPECT_EQ(s.position_stale_time_s, 0.005);
  EXPECT_EQ(s.hard_stroke_margin_m, 0.002);
  EXPECT_PROBLEM(edited("sensor_implausible_time_s: 0.01", "sensor_implausible_time_s: -0.01"),
                 "actuators[0].supervision.sensor_implausible_time_s = -0.01 is outside the "
                 "allowed range [0, 10]");
  EXPECT_PROBLEM(edited("sensor_stuck_time_s: 0.05", "sensor_stuck_time_s: 11"),
                 "supervision.sensor_stuck_time_s = 11 is outside the allowed range [0, 10]");
  EXPECT_PROBLEM(
      edited("sensor_stuck_excitation_fraction: 0.1", "sensor_stuck_excitation_fraction: 0"),
      "supervision.sensor_stuck_excitation_fraction = 0 is outside the allowed range [0.001, 2]");
  EXPECT_PROBLEM(edited("position_stale_time_s: 0.005", "position_stale_time_s: .nan"),
                 "supervision.position_stale_time_s = .nan is not finite");
  EXPECT_PROBLEM(edited("hard_stroke_margin_m: 0.002", "hard_stroke_margin_m: 0.5"),
                 "supervision.hard_stroke_margin_m = 0.5 is outside the allowed range [0, 0.1]");
  EXPECT_PROBLEM(edited("      hard_stroke_margin_m: 0.002", ""),
                 "supervision.hard_stroke_margin_m is missing (expected a number in [0, 0.1])");
}

TEST(ServiceConfig, BackendLinkLimitLoadsReachesTheLoopAndIsRangeChecked) {
  const ServiceConfig c = parse_service_config(
      edited("max_missed_frames: 10", "max_missed_frames: 25"), "test", kConfigDir);
  EXPECT_EQ(c.actuators.at(0).backend_link.max_missed_frames, 25);
  EXPECT_EQ(closed_loop_params(c.actuators.at(0), c.rt).link.max_missed_frames, 25);
  EXPECT_PROBLEM(
      edited("max_missed_frames: 10", "max_missed_frames: 0"),
      "actuators[0].backend_link.max_missed_frames = 0 is outside the allowed range [1, 1e+05]");
}

TEST(ServiceConfig, StaleTimeIsOffOrAtLeastTwoEncoderSamples) {
  EXPECT_PROBLEM(edited("position_stale_time_s: 0.005", "position_stale_time_s: 0.0015"),
                 "actuators[0].supervision.position_stale_time_s = 0.0015 must be 0 (off) or at "
                 "least two encoder sample periods, 2 / sensors.position_rate_hz = 0.002 s");
  EXPECT_EQ(problems_of(edited("position_stale_time_s: 0.005", "position_stale_time_s: 0")), "");
  EXPECT_EQ(problems_of(edited("position_stale_time_s: 0.005", "position_stale_time_s: 0.002")),
            "");
}

TEST(ServiceConfig, WrongStructureNamesTheKeyAndWhatWasExpected) {
  // A map where the list of actuators belongs.
  EXPECT_PROBLEM(edited("actuators:\n  - id: 1", "actuators:\n    id: 1"),
                 "test.yaml: actuators must be a list of actuators (entries starting with '- '), "
                 "not a map");
  EXPECT_PROBLEM(edited("actuators:\n", "actuators: 5\nunused:\n"),
                 "actuators must be a list of actuators (entries starting with '- '), not a "
                 "single value");
  // A single value or a list where a section belongs.
  EXPECT_PROBLEM(edited("rt:\n", "rt: 5\nunused:\n"), "test.yaml: rt must be a section");
  EXPECT_PROBLEM(edited("    supervision:\n", "    supervision: [1]\n    unused:\n"),
                 "actuators[0].supervision must be a section (a map of keys)");
  EXPECT_PROBLEM(edited("    tuning:\n", "    tuning: 3\n    unused:\n"),
                 "actuators[0].tuning must be a section (a map of keys)");
  EXPECT_PROBLEM("actuators:\n  - 5\n", "actuators[0] must be a map of keys, not a single value");
  EXPECT_PROBLEM(edited("    name: rig", "    name: [rig]"),
                 "actuators[0].name must be a text, not a list");
  EXPECT_PROBLEM(edited("    safe_state: hold", "    safe_state: {a: 1}"),
                 "actuators[0].safe_state = '<a map>' is not one of: hold, valve_null, retract");
  // Whole sections missing (yaml-cpp used to throw a raw "invalid node" here).
  EXPECT_PROBLEM("actuators:\n  - 5\n", "dds is missing (expected a section)");
  EXPECT_PROBLEM("actuators:\n  - 5\n", "rt is missing (expected a section)");
  std::string no_tuning = sample_text();
  const auto from = no_tuning.find("    tuning:");
  no_tuning.erase(from, no_tuning.find("    soft_limits:") - from);
  EXPECT_PROBLEM(no_tuning, "actuators[0].tuning is missing (expected a section)");
}

TEST(ServiceConfig, WrongStructureInAFileIsAConfigError) {
  const std::string path = ::testing::TempDir() + "isa-service-wrong-structure.yaml";
  {
    std::ofstream file(path);
    file << "dds: 7\nactuators:\n  rig: 1\n";
  }
  try {
    load_service_config(path);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ": dds must be a section (a map of keys)"), std::string::npos)
        << what;
    EXPECT_NE(what.find(path + ": actuators must be a list of actuators"), std::string::npos)
        << what;
  }
}

TEST(ServiceConfig, BrokenFilesAreErrors) {
  EXPECT_PROBLEM("dds: [1, 2\n", "test.yaml: not valid YAML");
  EXPECT_PROBLEM("- 1\n- 2\n", "expected a map of sections at the top level");
  EXPECT_PROBLEM(edited("actuators:\n", "actuators: []\nunused:\n"),
                 "actuators must be a non-empty list");
  EXPECT_THROW(load_service_config("/nonexistent/isa-service.yaml"), config::ConfigError);
}

}  // namespace
}  // namespace isa::service
