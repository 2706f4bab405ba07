// The plant parameter file: the shipped YAML equals the code defaults, and every class of bad
// input is rejected with a message naming the key, the value and the allowed range.
#include "isa/plant/parameter_file.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "isa/config/field_visitor.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::plant {
namespace {

using config::ConfigError;

// GoogleMock is not linked, so a plain substring assertion.
::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << part << "' not found in '" << text << "'";
}

const std::string kShippedPath = std::string(ISA_SOURCE_DIR) + "/plant/config/isa-plant.yaml";

// Records every field as (full key path, value); flags as 0/1.
class RecordingVisitor final : public config::FieldVisitor {
 public:
  std::vector<std::pair<std::string, double>> fields;

  void begin_section(std::string_view name) override { path_.emplace_back(name); }
  void end_section() override { path_.pop_back(); }
  void number(std::string_view name, double& value, config::Range) override {
    fields.emplace_back(key(name), value);
  }
  void integer(std::string_view name, int& value, config::Range) override {
    fields.emplace_back(key(name), value);
  }
  void flag(std::string_view name, bool& value) override {
    fields.emplace_back(key(name), value ? 1.0 : 0.0);
  }

 private:
  std::string key(std::string_view name) const {
    std::string text;
    for (const auto& part : path_) text += part + ".";
    return text + std::string(name);
  }
  std::vector<std::string> path_;
};

std::vector<std::pair<std::string, double>> record(PlantParams params) {
  RecordingVisitor visitor;
  describe(params, visitor);
  return visitor.fields;
}

// Full key paths of every scalar leaf in a YAML tree.
void collect_leaves(const YAML::Node& node, const std::string& prefix,
                    std::vector<std::string>& out) {
  if (!node.IsMap()) {
    out.push_back(prefix);
    return;
  }
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    collect_leaves(entry.second, prefix.empty() ? name : prefix + "." + name, out);
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

YAML::Node shipped() {
  return YAML::LoadFile(kShippedPath);
}

std::string emit(const YAML::Node& root) {
  YAML::Emitter out;
  out << root;
  return out.c_str();
}

// A file under the test temp directory, named after the running test.
std::string temp_path(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("isa_plant_") + info->test_suite_name() + "_" + info->name() +
                     "_" + suffix + ".yaml";
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

std::string write_temp(const std::string& text, const std::string& suffix = "params") {
  const std::string path = temp_path(suffix);
  std::ofstream out(path);
  out << text;
  return path;
}

std::string write_temp(const YAML::Node& root, const std::string& suffix = "params") {
  return write_temp(emit(root), suffix);
}

// Loads `path` expecting a ConfigError; returns its problems (empty and a failure otherwise).
std::vector<std::string> load_problems(const std::string& path) {
  try {
    load_plant_params(path);
  } catch (const ConfigError& e) {
    EXPECT_FALSE(e.problems().empty());
    return e.problems();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ConfigError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected ConfigError loading " << path << ", but it loaded";
  return {};
}

// Loads `path` expecting exactly one problem; returns it.
std::string load_single_problem(const std::string& path) {
  const std::vector<std::string> problems = load_problems(path);
  EXPECT_EQ(problems.size(), 1u) << ::testing::PrintToString(problems);
  return problems.empty() ? std::string() : problems.front();
}

std::vector<std::string> validate_problems(const PlantParams& params) {
  try {
    validate(params);
  } catch (const ConfigError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "validate() did not throw";
  return {};
}

// ---------------------------------------------------------------------------------------------
// The shipped file

TEST(ParameterFile, ShippedFileEqualsCodeDefaultsFieldByField) {
  const PlantParams loaded = load_plant_params(kShippedPath);
  const auto from_file = record(loaded);
  const auto from_code = record(default_plant_params());

  // The YAML file's leaf keys are exactly the described fields.
  std::vector<std::string> leaves;
  collect_leaves(shipped(), "", leaves);
  ASSERT_GE(from_code.size(), 80u);
  ASSERT_EQ(from_file.size(), from_code.size());
  std::vector<std::string> described;
  for (const auto& field : from_code) described.push_back(field.first);
  std::sort(leaves.begin(), leaves.end());
  std::sort(described.begin(), described.end());
  EXPECT_EQ(leaves, described);

  for (std::size_t i = 0; i < from_code.size(); ++i) {
    SCOPED_TRACE(from_code[i].first);
    EXPECT_EQ(from_file[i].first, from_code[i].first);
    // The YAML carries the retraction-land products to 7 significant digits, which is the
    // exact decimal product but may round differently from the multiplication in code; allow
    // a few ulps, nothing more.
    EXPECT_DOUBLE_EQ(from_file[i].second, from_code[i].second);
  }
}

TEST(ParameterFile, ShippedRetractionLandsAreScaledAndExtensionLandsAreNot) {
  const PlantParams p = load_plant_params(kShippedPath);
  const LandParams unscaled;
  for (const LandParams* land : {&p.valve.land_a, &p.valve.land_d}) {
    EXPECT_EQ(land->area_gradient_m2_m, unscaled.area_gradient_m2_m);
    EXPECT_EQ(land->saturation_area_m2, unscaled.saturation_area_m2);
  }
  for (const LandParams* land : {&p.valve.land_b, &p.valve.land_c}) {
    EXPECT_DOUBLE_EQ(land->area_gradient_m2_m, unscaled.area_gradient_m2_m * kRetractionLandScale);
    EXPECT_DOUBLE_EQ(land->saturation_area_m2, unscaled.saturation_area_m2 * kRetractionLandScale);
    EXPECT_EQ(land->gain_ratio, unscaled.gain_ratio);
    EXPECT_EQ(land->overlap_m, unscaled.overlap_m);
  }
}

TEST(ParameterFile, ShippedFileAndDefaultsPassValidation) {
  EXPECT_NO_THROW(validate(default_plant_params()));
  EXPECT_NO_THROW(validate(load_plant_params(kShippedPath)));
}

TEST(ParameterFile, EmittedShippedTreeLoadsIdentically) {
  // The edited-file tests below rely on a re-emitted tree being equivalent to the original.
  const PlantParams original = load_plant_params(kShippedPath);
  const PlantParams reemitted = load_plant_params(write_temp(shipped()));
  const auto a = record(original);
  const auto b = record(reemitted);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]);
  }
}

TEST(ParameterFile, EnvironmentVariableSelectsTheDefaultPath) {
  const char* previous = std::getenv("ISA_PLANT_PARAMS");
  const std::optional<std::string> saved =
      previous != nullptr ? std::optional<std::string>(previous) : std::nullopt;
  ASSERT_EQ(setenv("ISA_PLANT_PARAMS", "/some/where/else.yaml", 1), 0);
  EXPECT_EQ(default_plant_param_path(), "/some/where/else.yaml");
  ASSERT_EQ(unsetenv("ISA_PLANT_PARAMS"), 0);
  const std::string fallback = default_plant_param_path();
  EXPECT_TRUE(std::filesystem::exists(fallback)) << fallback;
  if (saved) setenv("ISA_PLANT_PARAMS", saved->c_str(), 1);
}

// ---------------------------------------------------------------------------------------------
// Bad input, one class at a time

TEST(ParameterFileErrors, MissingFieldNamesKeyAndRange) {
  YAML::Node root = shipped();
  ASSERT_TRUE(root["valve"].remove("damping_ratio"));
  const std::string path = write_temp(root);
  const std::string problem = load_single_problem(path);
  EXPECT_TRUE(Contains(problem, path));
  EXPECT_TRUE(Contains(problem, "valve.damping_ratio"));
  EXPECT_TRUE(Contains(problem, "missing"));
  EXPECT_TRUE(Contains(problem, "[0.05, 5]"));
}

TEST(ParameterFileErrors, NullValueCountsAsMissing) {
  YAML::Node root = shipped();
  root["valve"]["land_c"]["overlap_m"] = YAML::Node(YAML::NodeType::Null);
  const std::string problem = load_single_problem(write_temp(root));
  EXPECT_TRUE(Contains(problem, "valve.land_c.overlap_m"));
  EXPECT_TRUE(Contains(problem, "missing"));
  EXPECT_TRUE(Contains(problem, "[-0.001, 0.001]"));
}

TEST(ParameterFileErrors, MissingSectionIsOneProblemNamingIt) {
  YAML::Node root = shipped();
  ASSERT_TRUE(root.remove("friction"));
  const std::string problem = load_single_problem(write_temp(root));
  EXPECT_TRUE(Contains(problem, "friction"));
  EXPECT_TRUE(Contains(problem, "missing"));
}

TEST(ParameterFileErrors, NonFiniteValueNamesKeyAndSaysNotFinite) {
  const std::pair<double, const char*> cases[] = {
      {std::numeric_limits<double>::quiet_NaN(), ".nan"},
      {std::numeric_limits<double>::infinity(), ".inf"},
      {-std::numeric_limits<double>::infinity(), "-.inf"},
  };
  for (const auto& [value, spelled] : cases) {
    SCOPED_TRACE(spelled);
    YAML::Node root = shipped();
    root["valve"]["natural_frequency_rad_s"] = value;
    const std::string text = emit(root);
    ASSERT_TRUE(Contains(text, std::string("natural_frequency_rad_s: ") + spelled));
    const std::string problem = load_single_problem(write_temp(text, spelled + 1));
    EXPECT_TRUE(Contains(problem, "valve.natural_frequency_rad_s"));
    EXPECT_TRUE(Contains(problem, spelled));
    EXPECT_TRUE(Contains(problem, "not finite"));
    EXPECT_TRUE(Contains(problem, "[10, 1e+05]"));
  }
}

TEST(ParameterFileErrors, OutOfRangeValueNamesKeyValueAndRange) {
  YAML::Node root = shipped();
  root["fluid"]["bulk_modulus_Pa"] = -5;
  const std::string path = write_temp(root);
  const std::string problem = load_single_problem(path);
  EXPECT_TRUE(Contains(problem, path));
  EXPECT_TRUE(Contains(problem, "fluid.bulk_modulus_Pa"));
  EXPECT_TRUE(Contains(problem, "-5"));
  EXPECT_TRUE(Contains(problem, "[1e+07, 1e+10]"));
  EXPECT_EQ(problem, path + ": " + config::out_of_range("fluid.bulk_modulus_Pa", -5, {1e7, 1e10}));
}

TEST(ParameterFileErrors, RangeBoundsAreInclusive) {
  for (const double bound : {1e7, 1e10}) {
    YAML::Node root = shipped();
    root["fluid"]["bulk_modulus_Pa"] = bound;
    EXPECT_EQ(load_plant_params(write_temp(root)).fluid.bulk_modulus_Pa, bound);
  }
  YAML::Node root = shipped();
  root["fluid"]["bulk_modulus_Pa"] = std::nextafter(1e10, 2e10);
  EXPECT_TRUE(Contains(load_single_problem(write_temp(root, "above")), "fluid.bulk_modulus_Pa"));
}

TEST(ParameterFileErrors, UnknownKeyNamesFullPath) {
  YAML::Node root = shipped();
  root["valve"]["dampng_ratio"] = 0.7;  // next to the correct key
  const std::string path = write_temp(root);
  const std::string problem = load_single_problem(path);
  EXPECT_TRUE(Contains(problem, path));
  EXPECT_TRUE(Contains(problem, "valve.dampng_ratio"));
  EXPECT_TRUE(Contains(problem, "not a known key"));
  EXPECT_TRUE(Contains(problem, "damping_ratio"));  // the known keys are listed
}

TEST(ParameterFileErrors, UnknownKeysAtEveryDepth) {
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"valves"}, "valves"},
      {{"valve", "land_a", "overlap"}, "valve.land_a.overlap"},
      {{"load", "compliance", "enable"}, "load.compliance.enable"},
  };
  for (const auto& [where, full] : cases) {
    SCOPED_TRACE(full);
    YAML::Node root = shipped();
    YAML::Node node = root;
    for (std::size_t i = 0; i + 1 < where.size(); ++i) node.reset(node[where[i]]);
    node[where.back()] = 1.0;
    const std::string problem = load_single_problem(write_temp(root, where.back()));
    EXPECT_TRUE(Contains(problem, full + " is not a known key"));
  }
}

TEST(ParameterFileErrors, MisspelledKeyReportsBothTypoAndMissingField) {
  YAML::Node root = shipped();
  ASSERT_TRUE(root["valve"].remove("damping_ratio"));
  root["valve"]["dampng_ratio"] = 0.7;
  const std::vector<std::string> problems = load_problems(write_temp(root));
  ASSERT_EQ(problems.size(), 2u) << ::testing::PrintToString(problems);
  const std::string all = problems[0] + "\n" + problems[1];
  EXPECT_TRUE(Contains(all, "valve.dampng_ratio is not a known key"));
  EXPECT_TRUE(Contains(all, "valve.damping_ratio is missing"));
}

TEST(ParameterFileErrors, StringWhereNumberExpected) {
  YAML::Node root = shipped();
  root["valve"]["damping_ratio"] = "abc";
  const std::string problem = load_single_problem(write_temp(root));
  EXPECT_TRUE(Contains(problem, "valve.damping_ratio"));
  EXPECT_TRUE(Contains(problem, "'abc'"));
  EXPECT_TRUE(Contains(problem, "not a number"));
  EXPECT_TRUE(Contains(problem, "[0.05, 5]"));
}

TEST(ParameterFileErrors, SequenceWhereNumberExpected) {
  YAML::Node root = shipped();
  root["geometry"]["stroke_m"] = std::vector<double>{0.1, 0.2};
  const std::string problem = load_single_problem(write_temp(root));
  EXPECT_TRUE(Contains(problem, "geometry.stroke_m"));
  EXPECT_TRUE(Contains(problem, "not a number"));
}

TEST(ParameterFileErrors, ScalarWhereSectionExpected) {
  YAML::Node root = shipped();
  root["valve"]["land_b"] = 3.0;
  const std::string problem = load_single_problem(write_temp(root));
  EXPECT_TRUE(Contains(problem, "valve.land_b"));
  EXPECT_TRUE(Contains(problem, "must be a section"));
}

TEST(ParameterFileErrors, BadFlagAndFractionalInteger) {
  {
    YAML::Node root = shipped();
    root["sensors"]["ideal"] = "maybe";
    const std::string problem = load_single_problem(write_temp(root, "flag"));
    EXPECT_TRUE(Contains(problem, "sensors.ideal"));
    EXPECT_TRUE(Contains(problem, "'maybe'"));
    EXPECT_TRUE(Contains(problem, "not true or false"));
  }
  {
    YAML::Node root = shipped();
    root["sensors"]["pressure"]["bits"] = 12.5;
    const std::string problem = load_single_problem(write_temp(root, "integer"));
    EXPECT_TRUE(Contains(problem, "sensors.pressure.bits"));
    EXPECT_TRUE(Contains(problem, "12.5"));
    EXPECT_TRUE(Contains(problem, "whole number"));
    EXPECT_TRUE(Contains(problem, "[4, 24]"));
  }
}

TEST(ParameterFileErrors, CrossFieldRulesNameBothFields) {
  struct Case {
    const char* what;
    std::vector<std::string> section;
    std::string key;
    double value;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {"overlap above leakage breakpoint",
       {"valve", "land_a"},
       "overlap_m",
       0.03e-3,
       {"valve.land_a.overlap_m", "valve.land_a.leakage_breakpoint_m", "3e-05", "2e-05"}},
      {"overlap equal to leakage breakpoint",
       {"valve", "land_d"},
       "overlap_m",
       0.02e-3,
       {"valve.land_d.overlap_m", "valve.land_d.leakage_breakpoint_m"}},
      {"dual-gain breakpoint beyond spool range",
       {"valve", "land_c"},
       "dual_gain_breakpoint_m",
       0.7e-3,
       {"valve.land_c.dual_gain_breakpoint_m", "valve.spool_range_m", "7e-04"}},
      {"rod as wide as piston",
       {"geometry"},
       "rod_diameter_m",
       21.5e-3,
       {"geometry.rod_diameter_m", "geometry.piston_diameter_m", "0.0215"}},
      {"rod wider than piston",
       {"geometry"},
       "rod_diameter_m",
       30e-3,
       {"geometry.rod_diameter_m", "geometry.piston_diameter_m", "0.03"}},
      {"supply down to return",
       {"fluid"},
       "supply_pressure_Pa",
       1e5,
       {"fluid.return_pressure_Pa", "fluid.supply_pressure_Pa"}},
      {"channel min above max",
       {"sensors", "force"},
       "min",
       8000.0,
       {"sensors.force.min", "sensors.force.max"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    YAML::Node root = shipped();
    YAML::Node node = root;
    for (const auto& s : c.section) node.reset(node[s]);
    node[c.key] = c.value;
    const std::string problem = load_single_problem(write_temp(root, c.key));
    for (const auto& text : c.expected) EXPECT_TRUE(Contains(problem, text));
  }
}

TEST(ParameterFileErrors, CompliancePistonMassRuleOnlyWhenEnabled) {
  YAML::Node root = shipped();
  root["load"]["compliance"]["piston_mass_kg"] = 100.0;  // above the 77 kg load mass
  EXPECT_NO_THROW(load_plant_params(write_temp(root, "disabled")));
  root["load"]["compliance"]["enabled"] = true;
  const std::string problem = load_single_problem(write_temp(root, "enabled"));
  EXPECT_TRUE(Contains(problem, "load.compliance.piston_mass_kg"));
  EXPECT_TRUE(Contains(problem, "load.mass_kg"));
}

TEST(ParameterFileErrors, EveryProblemInAFileIsReported) {
  YAML::Node root = shipped();
  ASSERT_TRUE(root["valve"].remove("damping_ratio"));                       // missing
  root["geometry"]["stroke_m"] = std::numeric_limits<double>::quiet_NaN();  // not finite
  root["fluid"]["bulk_modulus_Pa"] = -5;                                    // out of range
  root["friction"]["colomb_N"] = 40.0;                                      // unknown key
  root["sensors"]["force"]["bits"] = "twelve";                              // not a number
  const std::string path = write_temp(root);
  try {
    load_plant_params(path);
    FAIL() << "loaded a file with five problems";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 5u) << e.what();
    const std::string what = e.what();
    for (const char* key : {"valve.damping_ratio", "geometry.stroke_m", "fluid.bulk_modulus_Pa",
                            "friction.colomb_N", "sensors.force.bits"}) {
      EXPECT_TRUE(Contains(what, key));
    }
    for (const auto& problem : e.problems()) {
      EXPECT_EQ(problem.rfind(path + ": ", 0), 0u) << problem;  // each prefixed by the file
      EXPECT_TRUE(Contains(what, problem));
    }
    // what() is one problem per line.
    EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 4);
  }
}

TEST(ParameterFileErrors, MissingFileNamesTheFile) {
  const std::string path = temp_path("does_not_exist");
  std::filesystem::remove(path);
  const std::string problem = load_single_problem(path);
  EXPECT_TRUE(Contains(problem, path));
  EXPECT_TRUE(Contains(problem, "cannot open"));
}

TEST(ParameterFileErrors, InvalidYamlNamesTheFile) {
  const std::string path = write_temp("geometry:\n  piston_diameter_m: [21.5e-3\n");
  const std::string problem = load_single_problem(path);
  EXPECT_TRUE(Contains(problem, path));
  EXPECT_TRUE(Contains(problem, "not valid YAML"));
}

TEST(ParameterFileErrors, NonMapDocumentIsRejected) {
  for (const char* text : {"", "42\n", "- a\n- b\n"}) {
    SCOPED_TRACE(::testing::PrintToString(text));
    const std::string path = write_temp(text);
    const std::string problem = load_single_problem(path);
    EXPECT_TRUE(Contains(problem, path));
    EXPECT_TRUE(Contains(problem, "expected a map"));
  }
}

// Known gaps (see the report of the test author); enable once yaml_loader.cpp handles them.
//
// A duplicate key silently overrides: yaml-cpp keeps both pairs, operator[] returns the first,
// and report_unknown_keys() only checks membership, so the second value is ignored.
TEST(ParameterFileErrors, DuplicateKeyIsAnError) {
  std::string text = read_text(kShippedPath);
  const std::size_t at = text.find("  damping_ratio: 0.7 ");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "  damping_ratio: 3.0\n");
  const std::string problem = load_single_problem(write_temp(text));
  EXPECT_TRUE(Contains(problem, "valve.damping_ratio"));
}

// A non-scalar map key makes report_unknown_keys() throw YAML::TypedBadConversion (from
// entry.first.as<std::string>()) instead of a ConfigError naming the file.
TEST(ParameterFileErrors, ComplexKeyIsAConfigError) {
  const std::string path = write_temp(read_text(kShippedPath) + "? [a, b]\n: 1\n");
  const std::string problem = load_single_problem(path);
  EXPECT_TRUE(Contains(problem, path));
}

// ---------------------------------------------------------------------------------------------
// validate() on parameters in memory

TEST(ParameterFileValidate, NonFiniteFieldIsNamed) {
  PlantParams p = default_plant_params();
  p.valve.natural_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::string> problems = validate_problems(p);
  ASSERT_EQ(problems.size(), 1u) << ::testing::PrintToString(problems);
  EXPECT_TRUE(Contains(problems[0], "valve.natural_frequency_rad_s"));
  EXPECT_TRUE(Contains(problems[0], "nan"));
  EXPECT_TRUE(Contains(problems[0], "[10, 1e+05]"));
  EXPECT_TRUE(Contains(problems[0], "plant parameters"));
}

TEST(ParameterFileValidate, NestedOutOfRangeAndCrossFieldProblemsAreAllNamed) {
  PlantParams p = default_plant_params();
  p.sensors.pressure.bits = 30;
  p.valve.land_b.leakage_breakpoint_m = 0.2e-3;  // beyond the dual-gain breakpoint
  p.friction.coulomb_N = std::numeric_limits<double>::infinity();
  const std::vector<std::string> problems = validate_problems(p);
  ASSERT_EQ(problems.size(), 3u) << ::testing::PrintToString(problems);
  std::string all;
  for (const auto& problem : problems) all += problem + "\n";
  EXPECT_TRUE(Contains(all, "sensors.pressure.bits = 30"));
  EXPECT_TRUE(Contains(all, "friction.coulomb_N = inf"));
  EXPECT_TRUE(Contains(all, "valve.land_b.leakage_breakpoint_m"));
  EXPECT_TRUE(Contains(all, "valve.land_b.dual_gain_breakpoint_m"));
}

}  // namespace
}  // namespace isa::plant
