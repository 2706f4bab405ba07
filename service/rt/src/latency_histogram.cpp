#include "isa/rt/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace isa::rt {

LatencyHistogram::LatencyHistogram(std::int64_t bin_width_ns) noexcept
    : bin_width_ns_(bin_width_ns > 0 ? bin_width_ns : 1) {}

void LatencyHistogram::add(std::int64_t duration_ns) noexcept {
  const std::int64_t value = std::max<std::int64_t>(duration_ns, 0);
  const std::int64_t index = std::min<std::int64_t>(value / bin_width_ns_, kBinCount - 1);
  ++bins_[static_cast<std::size_t>(index)];
  ++count_;
  max_ns_ = std::max(max_ns_, value);
}

std::int64_t LatencyHistogram::percentile(double q) const noexcept {
  if (count_ == 0) return 0;
  const double clamped = std::clamp(q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_))));
  std::uint64_t cumulative = 0;
  for (int i = 0; i < kBinCount; ++i) {
    cumulative += bins_[static_cast<std::size_t>(i)];
    if (cumulative >= rank) {
      // The last bin is open-ended: its only bound is the maximum.
      return i == kBinCount - 1 ? max_ns_ : std::min(bin_width_ns_ * (i + 1), max_ns_);
    }
  }
  return max_ns_;
}

LatencyHistogram LatencyHistogram::since(const LatencyHistogram& earlier) const noexcept {
  LatencyHistogram window(bin_width_ns_);
  for (int i = 0; i < kBinCount; ++i) {
    const auto index = static_cast<std::size_t>(i);
    const std::uint64_t before = earlier.bins_[index];
    window.bins_[index] = bins_[index] > before ? bins_[index] - before : 0;
    window.count_ += window.bins_[index];
    if (window.bins_[index] > 0) window.max_ns_ = std::min(bin_width_ns_ * (i + 1), max_ns_);
  }
  if (window.bins_[kBinCount - 1] > 0) window.max_ns_ = max_ns_;
  return window;
}

}  // namespace isa::rt
