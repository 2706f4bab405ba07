// Reads a parameter set described by a FieldVisitor from YAML, strictly: every field is
// required, values must be finite numbers inside their range (or a listed word, or a
// non-empty text), and keys that the description does not name (typos) or that are given
// twice are errors. All problems are collected and thrown together.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "isa/config/field_visitor.hpp"

namespace isa::config {

class YamlLoader final : public FieldVisitor {
 public:
  // `origin` names the file (or other source) in error messages; `root_path` is the key path
  // of `root` inside it ("" for the whole file, "actuators[0]" for an entry of a list).
  YamlLoader(const YAML::Node& root, std::string origin, std::string root_path = "");

  void begin_section(std::string_view name) override;
  void end_section() override;
  void number(std::string_view name, double& value, Range range) override;
  void integer(std::string_view name, int& value, Range range) override;
  void flag(std::string_view name, bool& value) override;
  void text(std::string_view name, std::string& value) override;
  void one_of(std::string_view name, std::size_t& index,
              std::span<const std::string_view> words) override;

  // A non-empty list of `what` under `name`, for the caller to read entry by entry (an
  // undefined node, the problem reported, if it is missing, not a list, or empty).
  YAML::Node list(std::string_view name, const std::string& what);

  // Reports unknown keys of the root and throws ConfigError if anything went wrong.
  void finish();

 private:
  struct Frame {
    YAML::Node node;  // invalid if the section is missing or not a map
    std::string path;
    std::vector<std::string> seen;
  };
  const YAML::Node* field(std::string_view name, const char* expected);
  std::string key(std::string_view name) const;
  void report_unknown_keys(const Frame& frame);
  void problem(const std::string& text) { problems_.push_back(origin_ + ": " + text); }

  std::string origin_;
  std::vector<Frame> stack_;
  std::vector<std::string> problems_;
  YAML::Node scratch_;
};

// Loads a YAML file; a missing or unparsable file is a ConfigError naming the file.
YAML::Node load_yaml_file(const std::string& path);

}  // namespace isa::config
