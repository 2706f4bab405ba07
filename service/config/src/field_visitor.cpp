#include "isa/config/field_visitor.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace isa::config {
namespace {

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) {
    if (!text.empty()) text += '\n';
    text += line;
  }
  return text;
}

}  // namespace

ConfigError::ConfigError(const std::vector<std::string>& problems)
    : std::runtime_error(join_lines(problems)), problems_(problems) {}

std::string format_number(double value) {
  // Shortest text that reads back as the same double: messages show the exact value.
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string format_range(Range range) {
  // Appends rather than "[" + ...: GCC 12 warns falsely (-Wrestrict) on const char* + string&&.
  std::string text("[");
  text += format_number(range.min);
  text += ", ";
  text += format_number(range.max);
  text += "]";
  return text;
}

std::string out_of_range(const std::string& key, double value, Range range) {
  return key + " = " + format_number(value) + " is outside the allowed range " +
         format_range(range);
}

std::string RangeValidator::key(std::string_view name) const {
  std::string text;
  for (const auto& part : path_) text += part + ".";  // sections only
  return text + std::string(name);
}

void RangeValidator::number(std::string_view name, double& value, Range range) {
  if (!std::isfinite(value) || value < range.min || value > range.max) {
    add_problem(out_of_range(key(name), value, range));
  }
}

void RangeValidator::integer(std::string_view name, int& value, Range range) {
  double as_double = value;
  number(name, as_double, range);
}

void RangeValidator::throw_if_problems() const {
  if (!problems_.empty()) throw ConfigError(problems_);
}

}  // namespace isa::config
