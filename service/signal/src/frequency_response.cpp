#include "isa/signal/frequency_response.hpp"

#include <cmath>
#include <numbers>

namespace isa::signal {

double FrequencyPoint::gain_dB() const {
  return 20.0 * std::log10(gain);
}

void unwrap_phase(std::vector<FrequencyPoint>& points) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    double p = points[i].phase_rad;
    while (p - points[i - 1].phase_rad > std::numbers::pi) p -= 2.0 * std::numbers::pi;
    while (p - points[i - 1].phase_rad < -std::numbers::pi) p += 2.0 * std::numbers::pi;
    points[i].phase_rad = p;
  }
}

namespace {

template <typename Value>
std::optional<double> first_fall_through(const std::vector<FrequencyPoint>& points, double level,
                                         Value value) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double v0 = value(points[i - 1]), v1 = value(points[i]);
    if (v0 >= level && v1 < level) {
      const double l0 = std::log(points[i - 1].frequency_hz);
      const double l1 = std::log(points[i].frequency_hz);
      return std::exp(l0 + (level - v0) * (l1 - l0) / (v1 - v0));
    }
  }
  if (!points.empty() && value(points.front()) < level) return points.front().frequency_hz;
  return std::nullopt;
}

}  // namespace

std::optional<double> bandwidth_hz(const std::vector<FrequencyPoint>& points, double level_dB) {
  return first_fall_through(points, level_dB, [](const FrequencyPoint& p) { return p.gain_dB(); });
}

std::optional<double> phase_crossing_hz(const std::vector<FrequencyPoint>& points,
                                        double phase_rad) {
  return first_fall_through(points, phase_rad, [](const FrequencyPoint& p) { return p.phase_rad; });
}

std::optional<double> phase_at_hz(const std::vector<FrequencyPoint>& points, double frequency_hz) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double f0 = points[i - 1].frequency_hz, f1 = points[i].frequency_hz;
    if (frequency_hz >= f0 && frequency_hz <= f1) {
      const double s = std::log(frequency_hz / f0) / std::log(f1 / f0);
      return points[i - 1].phase_rad + s * (points[i].phase_rad - points[i - 1].phase_rad);
    }
  }
  return std::nullopt;
}

}  // namespace isa::signal
