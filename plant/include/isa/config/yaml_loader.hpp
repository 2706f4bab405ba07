// Reads a parameter set described by a FieldVisitor from YAML, strictly: every field is
// required, values must be finite numbers inside their range, and keys that the description
// does not name (typos) are errors. All problems are collected and thrown together.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "isa/config/field_visitor.hpp"

namespace isa::config {

class YamlLoader final : public FieldVisitor {
 public:
  // `origin` names the file (or other source) in error messages.
  YamlLoader(const YAML::Node& root, std::string origin);

  void begin_section(std::string_view name) override;
  void end_section() override;
  void number(std::string_view name, double& value, Range range) override;
  void integer(std::string_view name, int& value, Range range) override;
  void flag(std::string_view name, bool& value) override;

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
