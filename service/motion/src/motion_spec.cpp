#include "isa/motion/motion_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace isa::motion {
namespace {

// An interval with open or closed ends, and its text "[lo, hi]" / "(lo, hi]".
struct Range {
  double lo, hi;
  bool lo_open = false;
  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && x <= hi; }
};

std::string outside(const char* field, double value, const Range& range) {
  char text[kMaxReasonLength + 1];
  std::snprintf(text, sizeof text, "%s = %.6g is outside %c%.6g, %.6g]", field, value,
                range.lo_open ? '(' : '[', range.lo, range.hi);
  return text;
}

std::string outside_count(const char* field, long long value, long long lo, long long hi) {
  char text[kMaxReasonLength + 1];
  std::snprintf(text, sizeof text, "%s = %lld is outside [%lld, %lld]", field, value, lo, hi);
  return text;
}

using Reason = std::optional<std::string>;

Reason check(const char* field, double value, const Range& range) {
  if (range.contains(value)) return std::nullopt;
  return outside(field, value, range);
}

// A per-move limit: 0 (the configured one) or up to the cap.
Reason check_limit(const char* field, double value, double cap) {
  return check(field, value, {0.0, cap});
}

Reason check_stroke_position(const char* field, double value, const MotionBounds& b) {
  return check(field, value, {b.min_position_m, b.max_position_m});
}

Reason check_frequency(const char* field, double value, const MotionBounds& b) {
  return check(field, value, {0.0, b.max_frequency_Hz, true});
}

// Centre inside the soft limits, amplitude keeping centre +/- amplitude inside them, and
// the peak velocity at `frequency_Hz` (the highest one) within the cap.
Reason check_oscillation(const MotionSpec& s, double frequency_Hz, const MotionBounds& b) {
  if (auto r = check_stroke_position("centre_position_m", s.centre_position_m, b)) return r;
  const double room =
      std::min(s.centre_position_m - b.min_position_m, b.max_position_m - s.centre_position_m);
  const double velocity_room = b.max_velocity_m_s / (2.0 * std::numbers::pi * frequency_Hz);
  return check("amplitude_m", s.amplitude_m, {0.0, std::min(room, velocity_room), true});
}

Reason check_sine(const MotionSpec& s, const MotionBounds& b) {
  if (auto r = check_frequency("frequency_Hz", s.frequency_Hz, b)) return r;
  if (auto r = check("duration_s", s.duration_s, {0.0, b.max_duration_s})) return r;
  return check_oscillation(s, s.frequency_Hz, b);
}

Reason check_sweep(const MotionSpec& s, const MotionBounds& b) {
  if (auto r = check_frequency("start_frequency_Hz", s.start_frequency_Hz, b)) return r;
  if (auto r = check("stop_frequency_Hz", s.stop_frequency_Hz,
                     {s.start_frequency_Hz, b.max_frequency_Hz, true})) {
    return r;
  }
  if (s.frequency_count < 2 || s.frequency_count > kMaxSweepPoints) {
    return outside_count("frequency_count", s.frequency_count, 2, kMaxSweepPoints);
  }
  if (s.settle_cycles > b.max_cycles) {
    return outside_count("settle_cycles", s.settle_cycles, 0, b.max_cycles);
  }
  if (s.measure_cycles < 1 || s.measure_cycles > b.max_cycles) {
    return outside_count("measure_cycles", s.measure_cycles, 1, b.max_cycles);
  }
  double length_s = 0.0;
  for (std::uint32_t k = 0; k < s.frequency_count; ++k) {
    length_s += (s.settle_cycles + s.measure_cycles) / sweep_frequency_Hz(s, k);
  }
  if (auto r = check("sweep length_s", length_s, {0.0, b.max_duration_s})) return r;
  return check_oscillation(s, s.stop_frequency_Hz, b);
}

Reason check_kind(const MotionSpec& s, const MotionBounds& b) {
  switch (s.kind) {
    case MotionKind::kMoveTo:
      if (auto r = check_stroke_position("target_position_m", s.target_position_m, b)) return r;
      if (auto r = check_limit("max_velocity_m_s", s.max_velocity_m_s, b.max_velocity_m_s)) {
        return r;
      }
      if (auto r = check_limit("max_acceleration_m_s2", s.max_acceleration_m_s2,
                               b.max_acceleration_m_s2)) {
        return r;
      }
      return check_limit("max_jerk_m_s3", s.max_jerk_m_s3, b.max_jerk_m_s3);
    case MotionKind::kStep:
      return check_stroke_position("target_position_m", s.target_position_m, b);
    case MotionKind::kSine:
      return check_sine(s, b);
    case MotionKind::kSweep:
      return check_sweep(s, b);
    case MotionKind::kStop:
      return check_limit("max_acceleration_m_s2", s.max_acceleration_m_s2, b.max_acceleration_m_s2);
  }
  return outside_count("kind", static_cast<int>(s.kind), 0, kMotionKindCount - 1);
}

}  // namespace

std::optional<std::string> validate(const MotionSpec& spec, const MotionBounds& bounds) {
  if (spec.start_time_ns < 0) {
    char text[kMaxReasonLength + 1];
    std::snprintf(text, sizeof text, "start_time_ns = %lld is outside [0, inf)",
                  static_cast<long long>(spec.start_time_ns));
    return text;
  }
  return check_kind(spec, bounds);
}

double sweep_frequency_Hz(const MotionSpec& spec, std::uint32_t k) {
  const double steps = spec.frequency_count > 1 ? spec.frequency_count - 1.0 : 1.0;
  return spec.start_frequency_Hz *
         std::pow(spec.stop_frequency_Hz / spec.start_frequency_Hz, k / steps);
}

}  // namespace isa::motion
