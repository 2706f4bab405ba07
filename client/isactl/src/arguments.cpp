#include "arguments.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <numbers>

namespace isactl {

namespace {

namespace ranges = isa::idl::ranges;

std::string shown(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// The messages are appended piece by piece (GCC 12 warns falsely, -Wrestrict, on chains of
// `"literal" + std::string`).
std::string joined(std::initializer_list<std::string_view> parts) {
  std::string text;
  for (const std::string_view part : parts) text.append(part);
  return text;
}

[[noreturn]] void reject(std::string_view flag, double value, std::string_view allowed) {
  throw UsageError(joined({flag, " = ", shown(value), " is outside ", allowed}));
}

std::string interval(double min, double max, std::string_view unit) {
  return joined({"[", shown(min), ", ", shown(max), "]", unit.empty() ? "" : " ", unit});
}

void require_finite(std::string_view flag, double value) {
  if (!std::isfinite(value)) reject(flag, value, "the finite numbers");
}

void require_positive(std::string_view flag, double value, std::string_view allowed) {
  require_finite(flag, value);
  if (!(value > 0.0)) reject(flag, value, allowed);
}

}  // namespace

double number_of(std::string_view flag, std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value))
    throw UsageError(joined({flag, " = \"", text, "\" is not a finite number"}));
  return value;
}

double position_m_from_mm(std::string_view flag, double mm) {
  require_finite(flag, mm);
  return mm * 1e-3;
}

double positive_m_from_mm(std::string_view flag, double mm) {
  require_positive(flag, mm, "(0, inf)");
  return mm * 1e-3;
}

double non_negative_m_from_mm(std::string_view flag, double mm) {
  require_finite(flag, mm);
  if (mm < 0.0) reject(flag, mm, "[0, inf) (0: the service's default)");
  return mm * 1e-3;
}

double positive_hz(std::string_view flag, double hz) {
  require_positive(flag, hz, "(0, inf) Hz");
  return hz;
}

double lambda_rad_s_from_hz(std::string_view flag, double hz) {
  constexpr double kRadPerHz = 2.0 * std::numbers::pi;
  const ranges::Range range = ranges::kSmcLambda_rad_s;
  require_finite(flag, hz);
  if (!range.contains(hz * kRadPerHz))
    reject(flag, hz, interval(range.min / kRadPerHz, range.max / kRadPerHz, "Hz"));
  return hz * kRadPerHz;
}

double rad_from_deg(std::string_view flag, double deg, ranges::Range range_rad) {
  constexpr double kRadPerDeg = std::numbers::pi / 180.0;
  require_finite(flag, deg);
  if (!range_rad.contains(deg * kRadPerDeg))
    reject(flag, deg, interval(range_rad.min / kRadPerDeg, range_rad.max / kRadPerDeg, "deg"));
  return deg * kRadPerDeg;
}

double non_negative_s(std::string_view flag, double s) {
  require_finite(flag, s);
  if (s < 0.0) reject(flag, s, "[0, inf) s");
  return s;
}

double positive_s_below(std::string_view flag, double s, double max_s) {
  require_finite(flag, s);
  if (!(s > 0.0 && s < max_s)) reject(flag, s, joined({"(0, ", shown(max_s), ") s"}));
  return s;
}

double within(std::string_view flag, double value, ranges::Range range, std::string_view unit) {
  require_finite(flag, value);
  if (!range.contains(value)) reject(flag, value, interval(range.min, range.max, unit));
  return value;
}

std::uint32_t count_in(std::string_view flag, long long value, long long min, long long max) {
  if (value < min || value > max) {
    throw UsageError(joined({flag, " = ", std::to_string(value), " is outside [",
                             std::to_string(min), ", ", std::to_string(max), "]"}));
  }
  return static_cast<std::uint32_t>(value);
}

std::uint32_t actuator_id_of(std::string_view flag, long long value) {
  return count_in(flag, value, ranges::kActuatorIdMin, ranges::kActuatorIdMax);
}

}  // namespace isactl
