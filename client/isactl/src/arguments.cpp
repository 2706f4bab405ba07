#include "arguments.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace isactl {

namespace {

[[noreturn]] void reject(std::string_view flag, double value, std::string_view allowed) {
  char text[192];
  std::snprintf(text, sizeof text, "%.*s = %.9g is outside %.*s", static_cast<int>(flag.size()),
                flag.data(), value, static_cast<int>(allowed.size()), allowed.data());
  throw UsageError(text);
}

void require_finite(std::string_view flag, double value) {
  if (!std::isfinite(value)) reject(flag, value, "the finite numbers");
}

void require_positive(std::string_view flag, double value, std::string_view allowed) {
  require_finite(flag, value);
  if (!(value > 0.0)) reject(flag, value, allowed);
}

}  // namespace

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

double rad_s_from_hz(std::string_view flag, double hz) {
  return 2.0 * std::numbers::pi * positive_hz(flag, hz);
}

double rad_from_deg(std::string_view flag, double deg) {
  require_finite(flag, deg);
  if (!(deg > 0.0 && deg < 180.0)) reject(flag, deg, "(0, 180) deg");
  return deg * std::numbers::pi / 180.0;
}

double non_negative_s(std::string_view flag, double s) {
  require_finite(flag, s);
  if (s < 0.0) reject(flag, s, "[0, inf) s");
  return s;
}

double finite(std::string_view flag, double value) {
  require_finite(flag, value);
  return value;
}

std::uint32_t count_in(std::string_view flag, long long value, long long min, long long max) {
  if (value < min || value > max) {
    const std::string allowed = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
    reject(flag, static_cast<double>(value), allowed);
  }
  return static_cast<std::uint32_t>(value);
}

}  // namespace isactl
