// The allowed ranges of the wire's numeric fields, in one table: the service validates its
// configuration and the requests it gets against them, and the clients check what a user typed
// before sending (isactl shows the range in the user's unit: mm, Hz, deg), so no client has to
// parse the prose of a rejection. Inclusive bounds, SI units (the unit is in the name).
//
// Header-only and free of DDS, so code without the IDL library (the controllers' tuning types)
// can include it.
#pragma once

#include <cstdint>
#include <numbers>

namespace isa::idl::ranges {

struct Range {
  double min;
  double max;
  constexpr bool contains(double value) const { return value >= min && value <= max; }
};

// Actuator ids: 1..2^31-1 (the configuration stores an int; 0 is ALL_ACTUATORS in an AllStop).
inline constexpr std::uint32_t kActuatorIdMin = 1;
inline constexpr std::uint32_t kActuatorIdMax = 2147483647u;
inline constexpr Range kActuatorId{kActuatorIdMin, kActuatorIdMax};

// SmcTuning (isa::control::SmcTuning). Above 150 Hz the valve (200 Hz, 0.3 ms delay) makes the
// loop unstable long before; the range still lets a user find the limit (paper: 50-55 Hz).
inline constexpr Range kSmcLambda_rad_s{1e-3, 2.0 * std::numbers::pi * 150.0};
inline constexpr Range kSmcEta_m_s3{0.0, 1e6};
inline constexpr Range kSmcGainBound{1.0, 10.0};
inline constexpr Range kSmcGFactor{0.0, 10.0};

// LinearTuning (isa::control::LinearTuning).
inline constexpr Range kLinearDampingRatio{0.1, 2.0};
inline constexpr Range kLinearPhaseMargin_rad{10.0 * std::numbers::pi / 180.0,
                                              85.0 * std::numbers::pi / 180.0};

}  // namespace isa::idl::ranges
