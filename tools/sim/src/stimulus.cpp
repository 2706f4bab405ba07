#include "stimulus.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace isa::sim {
namespace {

std::vector<Stimulus::Segment> sweep_segments(const DemandSpec& d) {
  std::vector<Stimulus::Segment> segments;
  if (d.kind != DemandKind::kSteppedSine) return segments;
  double t = d.start_time_s;
  for (double f : d.sweep_frequencies_hz()) {
    const int settle =
        std::max(d.settle_cycles, static_cast<int>(std::ceil(d.settle_min_s * f - 1e-9)));
    const int measure =
        std::max(d.measure_cycles, static_cast<int>(std::ceil(d.measure_min_s * f - 1e-9)));
    segments.push_back({f, t, t + settle / f, t + (settle + measure) / f});
    t = segments.back().end_s;
  }
  return segments;
}

control::Demand sine(double t, double start_m, double amplitude_m, double f) {
  if (t <= 0.0) return {start_m, 0.0, 0.0, 0.0};
  const double w = 2.0 * std::numbers::pi * f;
  const double s = std::sin(w * t), c = std::cos(w * t);
  return {start_m + amplitude_m * s, amplitude_m * w * c, -amplitude_m * w * w * s,
          -amplitude_m * w * w * w * c};
}

}  // namespace

Stimulus::Stimulus(const Scenario& scenario)
    : demand_(scenario.demand),
      start_m_(scenario.start_position_m),
      segments_(sweep_segments(scenario.demand)) {}

control::DemandSource Stimulus::source() const {
  switch (demand_.shaping) {
    case Shaping::kFourPole:
      return control::DemandSource::kLinearFilter;
    case Shaping::kTrajectory:
      return control::DemandSource::kConstrainedTrajectory;
    case Shaping::kRaw:
      break;
  }
  return control::DemandSource::kRaw;
}

const Stimulus::Segment& Stimulus::segment_at(double t_s) const {
  std::size_t k = 0;
  while (k + 1 < segments_.size() && t_s >= segments_[k].end_s) ++k;
  return segments_[k];
}

double Stimulus::raw_m(double t_s) const {
  const DemandSpec& d = demand_;
  const double since = t_s - d.start_time_s;
  switch (d.kind) {
    case DemandKind::kStep:
      return since >= 0.0 ? start_m_ + d.amplitude_m : start_m_;
    case DemandKind::kRamp: {
      const double travel =
          std::min(d.ramp_velocity_m_s * std::max(since, 0.0), std::abs(d.amplitude_m));
      return start_m_ + std::copysign(travel, d.amplitude_m);
    }
    case DemandKind::kSine:
      return sine(since, start_m_, d.amplitude_m, d.frequency_hz).position_m;
    case DemandKind::kSteppedSine: {
      const Segment& s = segment_at(t_s);
      return sine(t_s - s.start_s, start_m_, d.amplitude_m, s.frequency_hz).position_m;
    }
  }
  return start_m_;
}

motion::TimedSetpoint Stimulus::setpoint(std::int64_t time_ns) const {
  const DemandSpec& d = demand_;
  const double t = static_cast<double>(time_ns) * 1e-9;
  if (d.kind == DemandKind::kStep || d.kind == DemandKind::kRamp) {
    const double raw = raw_m(t);
    const bool ramping = d.kind == DemandKind::kRamp && t >= d.start_time_s &&
                         std::abs(raw - start_m_) < std::abs(d.amplitude_m);
    const double velocity = ramping ? std::copysign(d.ramp_velocity_m_s, d.amplitude_m) : 0.0;
    motion::TimedSetpoint sp = motion::planned_setpoint(time_ns, {raw, velocity, 0.0, 0.0});
    sp.use_generator = d.shaping != Shaping::kRaw;
    return sp;
  }
  const Segment* segment = d.kind == DemandKind::kSteppedSine ? &segment_at(t) : nullptr;
  return motion::planned_setpoint(
      time_ns, segment != nullptr
                   ? sine(t - segment->start_s, start_m_, d.amplitude_m, segment->frequency_hz)
                   : sine(t - d.start_time_s, start_m_, d.amplitude_m, d.frequency_hz));
}

}  // namespace isa::sim
