// A parameter set describes its fields once, through a FieldVisitor; the YAML loader, the
// validator and the writer are visitors, so names and ranges cannot drift apart.
// Not real-time: configuration time only.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace isa::config {

// Inclusive range of allowed values.
struct Range {
  double min;
  double max;
};

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void begin_section(std::string_view name) = 0;
  virtual void end_section() = 0;
  virtual void number(std::string_view name, double& value, Range range) = 0;
  virtual void integer(std::string_view name, int& value, Range range) = 0;
  virtual void flag(std::string_view name, bool& value) = 0;
};

// A configuration error; what() lists every problem found, one per line, each naming the key
// path, the offending value and the allowed range.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::vector<std::string>& problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// Formats a range as "[min, max]"; numbers in their shortest exact form.
std::string format_range(Range range);
std::string format_number(double value);
// "<key> = <value> is outside the allowed range [min, max]"
std::string out_of_range(const std::string& key, double value, Range range);

// Checks values already in memory against their ranges (e.g. after programmatic overrides).
// `check_cross_fields` runs after the per-field pass with the list of problems so far.
class RangeValidator final : public FieldVisitor {
 public:
  // `origin` (a file name, or "plant parameters") prefixes every message.
  explicit RangeValidator(std::string origin) : origin_(std::move(origin)) {}
  void begin_section(std::string_view name) override { path_.emplace_back(name); }
  void end_section() override { path_.pop_back(); }
  void number(std::string_view name, double& value, Range range) override;
  void integer(std::string_view name, int& value, Range range) override;
  void flag(std::string_view, bool&) override {}

  void add_problem(const std::string& problem) { problems_.push_back(origin_ + ": " + problem); }
  // Throws ConfigError if any problem was recorded.
  void throw_if_problems() const;

 private:
  std::string key(std::string_view name) const;
  std::string origin_;
  std::vector<std::string> path_;
  std::vector<std::string> problems_;
};

// Validates a parameter set that has `void describe(FieldVisitor&)`: every field against its
// range; throws ConfigError naming each problem, prefixed with `origin`.
template <class Described>
void validate_fields(const Described& params, std::string origin) {
  Described copy = params;
  RangeValidator validator(std::move(origin));
  copy.describe(validator);
  validator.throw_if_problems();
}

}  // namespace isa::config
