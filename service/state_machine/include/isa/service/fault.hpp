// Fault bits and limit flags of an actuator, with stable numbers: they are mirrored exactly
// by the FAULT_* and LIMIT_* constants of idl/isa.idl (a test checks it). Never renumber,
// only add.
//
// Faults (bits 0-15) are hard faults: the first one takes the actuator to FAULT, every one
// latches until a RESET, and a RESET succeeds only once no fault cause is present any more.
// Limit flags are not faults: they are set while their condition holds and never latch.
#pragma once

#include <cstdint>
#include <string_view>

namespace isa::service {

// A set of Fault bits.
using FaultSet = std::uint32_t;

enum class Fault : std::uint32_t {
  kFollowingError = 1u << 0,         // |demand - position| beyond its limit for too long
  kSupplyPressureLoss = 1u << 1,     // supply pressure below its minimum
  kPositionSensor = 1u << 2,         // encoder stale or non-finite
  kSpoolSensor = 1u << 3,            // spool Hall sensor implausible
  kForceSensor = 1u << 4,            // load cell implausible
  kPressureSensor = 1u << 5,         // a pressure channel implausible
  kHardStrokeLimit = 1u << 6,        // position beyond the hard stroke limits
  kEstimatorDiverged = 1u << 7,      // state estimate non-finite
  kControllerOutput = 1u << 8,       // spool demand non-finite
  kBackendLink = 1u << 9,            // backend frames lost
  kRtOverrun = 1u << 10,             // too many late cycles in a row, or a stall on hardware
  kSustainedOscillation = 1u << 11,  // the closed loop limit-cycles (spool end to end)
};
inline constexpr int kFaultCount = 12;
inline constexpr FaultSet kAllFaults = (1u << kFaultCount) - 1u;

constexpr FaultSet bit(Fault fault) {
  return static_cast<FaultSet>(fault);
}

// The fault's name as in configuration and logs ("following_error"); "unknown" otherwise.
std::string_view fault_name(Fault fault);

// A set of LimitFlag bits.
using LimitFlags = std::uint32_t;

enum class LimitFlag : std::uint32_t {
  kSpoolSaturated = 1u << 0,  // the demanded gain needs more than the full spool
  kSoftStroke = 1u << 1,      // demand clamped to the soft stroke limits
  kSetpointStale = 1u << 2,   // setpoint stream late: holding the last setpoint
};

constexpr LimitFlags bit(LimitFlag flag) {
  return static_cast<LimitFlags>(flag);
}

}  // namespace isa::service
