// isa::config on a small described set with every kind of field (number, integer, flag,
// text, word): the YAML loader reads each once through the set's describe(); a bad word names
// the key, the value and the allowed words; a missing text or word and a key given twice are
// errors naming the key; the range validator checks numbers and leaves texts and words alone.
#include "isa/config/field_visitor.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <string>

#include "isa/config/yaml_loader.hpp"

namespace isa::config {
namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr std::array<Word<Colour>, 3> kColourWords{
    {{"red", Colour::kRed}, {"green", Colour::kGreen}, {"blue", Colour::kBlue}}};

struct Sample {
  double gain = 1.0;
  int count = 2;
  bool enabled = false;
  std::string name = "unset";
  Colour colour = Colour::kRed;

  void describe(FieldVisitor& v) {
    v.number("gain", gain, {0.0, 10.0});
    v.integer("count", count, {0.0, 100.0});
    v.flag("enabled", enabled);
    v.begin_section("label");
    v.text("name", name);
    v.word("colour", kColourWords, colour);
    v.end_section();
  }
};

Sample load(const std::string& yaml) {
  Sample s;
  YamlLoader loader(YAML::Load(yaml), "test.yaml");
  s.describe(loader);
  loader.finish();
  return s;
}

std::string problems_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kGood =
    "gain: 2.5\ncount: 7\nenabled: true\nlabel:\n  name: left arm\n  colour: blue\n";

TEST(FieldVisitor, EveryKindOfFieldLoads) {
  const Sample s = load(kGood);
  EXPECT_EQ(s.gain, 2.5);
  EXPECT_EQ(s.count, 7);
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.name, "left arm");
  EXPECT_EQ(s.colour, Colour::kBlue);
}

TEST(FieldVisitor, ABadWordNamesKeyValueAndTheAllowedWords) {
  const std::string p =
      problems_of("gain: 2.5\ncount: 7\nenabled: true\nlabel:\n  name: x\n  colour: purple\n");
  EXPECT_NE(p.find("test.yaml: label.colour = 'purple' is not one of: red, green, blue"),
            std::string::npos)
      << p;
  // A map where a word belongs is named too.
  const std::string map =
      problems_of("gain: 2.5\ncount: 7\nenabled: true\nlabel:\n  name: x\n  colour: {a: 1}\n");
  EXPECT_NE(map.find("label.colour = '<a map>' is not one of: red, green, blue"), std::string::npos)
      << map;
}

TEST(FieldVisitor, MissingTextAndWordAreNamedWithWhatIsExpected) {
  const std::string p = problems_of("gain: 2.5\ncount: 7\nenabled: true\nlabel: {}\n");
  EXPECT_NE(p.find("label.name is missing (expected a text)"), std::string::npos) << p;
  EXPECT_NE(p.find("label.colour is missing (expected one of: red, green, blue)"),
            std::string::npos)
      << p;
}

TEST(FieldVisitor, EmptyOrStructuredTextIsRefused) {
  const std::string empty =
      problems_of("gain: 2.5\ncount: 7\nenabled: true\nlabel:\n  name: ''\n  colour: red\n");
  EXPECT_NE(empty.find("label.name must not be empty"), std::string::npos) << empty;
  const std::string list =
      problems_of("gain: 2.5\ncount: 7\nenabled: true\nlabel:\n  name: [a]\n  colour: red\n");
  EXPECT_NE(list.find("label.name must be a text, not a list"), std::string::npos) << list;
}

TEST(FieldVisitor, ATextOrWordGivenTwiceIsAnError) {
  const std::string p = problems_of(
      "gain: 2.5\ncount: 7\nenabled: true\nlabel:\n  name: a\n  colour: red\n  name: b\n"
      "  colour: green\n");
  EXPECT_NE(p.find("label.name is given more than once"), std::string::npos) << p;
  EXPECT_NE(p.find("label.colour is given more than once"), std::string::npos) << p;
}

TEST(FieldVisitor, RangeValidatorChecksNumbersAndLeavesWordsAlone) {
  Sample s;
  s.gain = 11.0;
  s.colour = Colour::kGreen;
  try {
    validate_fields(s, "sample");
    FAIL() << "gain 11 is out of range";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_EQ(e.problems()[0], "sample: gain = 11 is outside the allowed range [0, 10]");
  }
  s.gain = 1.0;
  EXPECT_NO_THROW(validate_fields(s, "sample"));
}

}  // namespace
}  // namespace isa::config
