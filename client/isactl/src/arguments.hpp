// The conversions from isactl's user units (mm, Hz, deg: the unit in the flag name) to the
// SI units on the wire, with the checks isactl can make itself: a flag's text must be a finite
// number (NaN, inf and malformed text are errors naming the flag), positive where the flag's
// meaning requires it, and within the wire's range where isa/idl/ranges.hpp has one (tuning,
// actuator ids), shown in the user's unit. The service checks the rest (stroke, limits) and
// says why in its rejection.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "isa/idl/ranges.hpp"

namespace isactl {

// A bad command line (exit code 2). The message names the flag, the value and what is allowed.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The finite number `text` of `flag` (the whole text: "12", "-3.5", "1e-3"); NaN, inf, an empty
// or malformed text throw UsageError naming the flag and the text.
double number_of(std::string_view flag, std::string_view text);

// Millimetres of `flag` to metres; any finite value.
double position_m_from_mm(std::string_view flag, double mm);
// Millimetres (per second, ...) of `flag` to metres; > 0.
double positive_m_from_mm(std::string_view flag, double mm);
// Millimetres of `flag` to metres; >= 0 (0: the service's default).
double non_negative_m_from_mm(std::string_view flag, double mm);
// Hz of `flag`, > 0 and finite.
double positive_hz(std::string_view flag, double hz);
// SMC lambda given in Hz as an angular frequency [rad/s], within the wire's range (shown in Hz).
double lambda_rad_s_from_hz(std::string_view flag, double hz);
// Degrees of `flag` to radians, within `range_rad` (shown in degrees).
double rad_from_deg(std::string_view flag, double deg, isa::idl::ranges::Range range_rad);
// Seconds of `flag`, >= 0 and finite.
double non_negative_s(std::string_view flag, double s);
// Seconds of `flag`, in (0, max_s).
double positive_s_below(std::string_view flag, double s, double max_s);
// A value of `flag` in SI (a gain, eta in m/s^3) within `range`; `unit` is shown after it.
double within(std::string_view flag, double value, isa::idl::ranges::Range range,
              std::string_view unit = {});
// A count of `flag` within [min, max].
std::uint32_t count_in(std::string_view flag, long long value, long long min, long long max);
// An actuator id of `flag` within isa::idl::ranges::kActuatorId.
std::uint32_t actuator_id_of(std::string_view flag, long long value);

}  // namespace isactl
