// The conversions from isactl's user units (mm, Hz, deg: the unit in the flag name) to the
// SI units on the wire, with the checks isactl can make itself: a value must be a finite
// number and, where the flag's meaning requires it, positive. The service checks the rest
// (stroke, limits, tuning ranges) and says why in its rejection.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace isactl {

// A bad command line (exit code 2). The message names the flag, the value and what is allowed.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Millimetres of `flag` to metres; any finite value.
double position_m_from_mm(std::string_view flag, double mm);
// Millimetres (per second, ...) of `flag` to metres; > 0.
double positive_m_from_mm(std::string_view flag, double mm);
// Millimetres of `flag` to metres; >= 0 (0: the service's default).
double non_negative_m_from_mm(std::string_view flag, double mm);
// Hz of `flag`, > 0 and finite.
double positive_hz(std::string_view flag, double hz);
// A frequency in Hz of `flag` (> 0) as an angular frequency [rad/s] (SMC lambda).
double rad_s_from_hz(std::string_view flag, double hz);
// Degrees of `flag`, in (0, 180), to radians.
double rad_from_deg(std::string_view flag, double deg);
// Seconds of `flag`, >= 0 and finite.
double non_negative_s(std::string_view flag, double s);
// A finite value of `flag` (gains given in SI).
double finite(std::string_view flag, double value);
// A count of `flag` within [min, max].
std::uint32_t count_in(std::string_view flag, long long value, long long min, long long max);

}  // namespace isactl
