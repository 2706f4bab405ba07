// A parameter set describes its fields once, through a FieldVisitor; the YAML loader, the
// validator and the writer are visitors, so names and ranges cannot drift apart.
// Not real-time: configuration time only.
#pragma once

#include <array>
#include <cstddef>
#include <span>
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

// One of a fixed list of words naming the values of an enumeration.
template <class E>
struct Word {
  std::string_view word;
  E value;
};

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void begin_section(std::string_view name) = 0;
  virtual void end_section() = 0;
  virtual void number(std::string_view name, double& value, Range range) = 0;
  virtual void integer(std::string_view name, int& value, Range range) = 0;
  virtual void flag(std::string_view name, bool& value) = 0;
  // A non-empty plain text, and one word out of `words` (`index` into it). Visitors that only
  // care about numbers (the range validator, writers of number-only sets) ignore both.
  virtual void text(std::string_view /*name*/, std::string& /*value*/) {}
  virtual void one_of(std::string_view /*name*/, std::size_t& /*index*/,
                      std::span<const std::string_view> /*words*/) {}

  // An enumeration spelt as one of `words`: one_of on its index.
  template <class E, std::size_t N>
  void word(std::string_view name, const std::array<Word<E>, N>& words, E& value) {
    std::array<std::string_view, N> spellings;
    std::size_t index = 0;
    for (std::size_t i = 0; i < N; ++i) {
      spellings[i] = words[i].word;
      if (words[i].value == value) index = i;
    }
    one_of(name, index, spellings);
    value = words[index].value;
  }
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
