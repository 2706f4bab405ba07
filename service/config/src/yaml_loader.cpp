#include "isa/config/yaml_loader.hpp"

#include <algorithm>
#include <cmath>

namespace isa::config {
namespace {

// What a node is, for messages that say what was found instead of what was expected.
const char* kind_of(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "a single value";
    default:
      return "an empty value";
  }
}

}  // namespace

YamlLoader::YamlLoader(const YAML::Node& root, std::string origin, std::string root_path)
    : origin_(std::move(origin)) {
  if (!root.IsMap()) {
    problem(root_path.empty() ? "expected a map of sections at the top level"
                              : root_path + " must be a map of keys, not " + kind_of(root));
  }
  stack_.push_back(Frame{root.IsMap() ? root : YAML::Node(), std::move(root_path), {}});
}

std::string YamlLoader::key(std::string_view name) const {
  const std::string& parent = stack_.back().path;
  return parent.empty() ? std::string(name) : parent + "." + std::string(name);
}

const YAML::Node* YamlLoader::field(std::string_view name, const char* expected) {
  Frame& frame = stack_.back();
  if (!frame.node.IsDefined() || !frame.node.IsMap()) return nullptr;  // reported by parent
  frame.seen.emplace_back(name);
  scratch_.reset(frame.node[std::string(name)]);
  if (!scratch_.IsDefined() || scratch_.IsNull()) {
    problem(key(name) + " is missing (expected " + expected + ")");
    return nullptr;
  }
  return &scratch_;
}

void YamlLoader::begin_section(std::string_view name) {
  const YAML::Node* node = field(name, "a section");
  YAML::Node section;
  if (node != nullptr) {
    if (node->IsMap()) {
      section.reset(*node);
    } else {
      problem(key(name) + " must be a section (a map of keys)");
    }
  }
  stack_.push_back(Frame{section, key(name), {}});
}

void YamlLoader::end_section() {
  report_unknown_keys(stack_.back());
  stack_.pop_back();
}

void YamlLoader::report_unknown_keys(const Frame& frame) {
  if (!frame.node.IsDefined() || !frame.node.IsMap()) return;
  const std::string where = frame.path.empty() ? "the top level" : frame.path;
  std::vector<std::string> names;
  for (const auto& entry : frame.node) {
    if (!entry.first.IsScalar()) {
      problem(where + " has a key that is not a plain name");
      continue;
    }
    const std::string name = entry.first.Scalar();
    const std::string full = frame.path.empty() ? name : frame.path + "." + name;
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      problem(full + " is given more than once");  // yaml-cpp would silently keep the first
    }
    names.push_back(name);
    if (std::find(frame.seen.begin(), frame.seen.end(), name) == frame.seen.end()) {
      std::string known;
      for (const auto& k : frame.seen) known += (known.empty() ? "" : ", ") + k;
      problem(full + " is not a known key (known here: " + known + ")");
    }
  }
}

void YamlLoader::number(std::string_view name, double& value, Range range) {
  const std::string expected = "a number in " + format_range(range);
  const YAML::Node* node = field(name, expected.c_str());
  if (node == nullptr) return;
  double parsed = 0.0;
  if (!node->IsScalar() || !YAML::convert<double>::decode(*node, parsed)) {
    problem(key(name) + " = '" +
            (node->IsScalar() ? node->Scalar() : std::string("<not a scalar>")) +
            "' is not a number (expected " + expected + ")");
    return;
  }
  if (!std::isfinite(parsed)) {
    problem(key(name) + " = " + node->Scalar() + " is not finite (expected " + expected + ")");
    return;
  }
  if (parsed < range.min || parsed > range.max) {
    problem(out_of_range(key(name), parsed, range));
    return;
  }
  value = parsed;
}

void YamlLoader::integer(std::string_view name, int& value, Range range) {
  double parsed = value;
  const std::size_t before = problems_.size();
  number(name, parsed, range);
  if (problems_.size() != before) return;
  if (parsed != std::floor(parsed)) {
    problem(key(name) + " = " + format_number(parsed) + " must be a whole number in " +
            format_range(range));
    return;
  }
  value = static_cast<int>(parsed);
}

void YamlLoader::flag(std::string_view name, bool& value) {
  const YAML::Node* node = field(name, "true or false");
  if (node == nullptr) return;
  bool parsed = false;
  if (!node->IsScalar() || !YAML::convert<bool>::decode(*node, parsed)) {
    problem(key(name) + " = '" +
            (node->IsScalar() ? node->Scalar() : std::string("<not a scalar>")) +
            "' is not true or false");
    return;
  }
  value = parsed;
}

void YamlLoader::text(std::string_view name, std::string& value) {
  const YAML::Node* node = field(name, "a text");
  if (node == nullptr) return;
  if (!node->IsScalar()) {
    problem(key(name) + " must be a text, not " + kind_of(*node));
  } else if (node->Scalar().empty()) {
    problem(key(name) + " must not be empty");
  } else {
    value = node->Scalar();
  }
}

void YamlLoader::one_of(std::string_view name, std::size_t& index,
                        std::span<const std::string_view> words) {
  std::string allowed;
  for (const auto& w : words) allowed += (allowed.empty() ? "" : ", ") + std::string(w);
  const YAML::Node* node = field(name, ("one of: " + allowed).c_str());
  if (node == nullptr) return;
  const std::string value =
      node->IsScalar() ? node->Scalar() : std::string("<") + kind_of(*node) + ">";
  const auto found = std::find(words.begin(), words.end(), value);
  if (found == words.end()) {
    problem(key(name) + " = '" + value + "' is not one of: " + allowed);
    return;
  }
  index = static_cast<std::size_t>(found - words.begin());
}

YAML::Node YamlLoader::list(std::string_view name, const std::string& what) {
  const YAML::Node* node = field(name, ("a list of " + what).c_str());
  if (node == nullptr) return YAML::Node(YAML::NodeType::Undefined);
  if (!node->IsSequence()) {
    problem(key(name) + " must be a list of " + what + " (entries starting with '- '), not " +
            kind_of(*node));
    return YAML::Node(YAML::NodeType::Undefined);
  }
  if (node->size() == 0) {
    problem(key(name) + " must be a non-empty list of " + what);
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return *node;
}

void YamlLoader::finish() {
  report_unknown_keys(stack_.front());
  if (!problems_.empty()) throw ConfigError(problems_);
}

YAML::Node load_yaml_file(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError({path + ": cannot open the file"});
  } catch (const YAML::ParserException& e) {
    throw ConfigError({path + ": not valid YAML: " + e.what()});
  }
}

}  // namespace isa::config
