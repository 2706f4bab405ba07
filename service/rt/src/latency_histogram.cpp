#include "isa/rt/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace isa::rt {

LatencyHistogram::LatencyHistogram(std::int64_t bin_width_ns) noexcept
    : bin_width_ns_(bin_width_ns > 0 ? bin_width_ns : 1) {}

int LatencyHistogram::index_of(std::int64_t value, std::int64_t bin_width_ns) noexcept {
  const std::int64_t linear = value / bin_width_ns;
  if (linear < kBinCount) return static_cast<int>(linear);
  const double octaves =
      std::log2(static_cast<double>(value) / static_cast<double>(bin_width_ns * kBinCount));
  const auto k = static_cast<int>(std::floor(octaves * kOverflowBinsPerOctave));
  return kBinCount + std::clamp(k, 0, kOverflowBinCount - 1);
}

std::int64_t LatencyHistogram::upper_edge(int index) const noexcept {
  if (index < kBinCount) return std::min(bin_width_ns_ * (index + 1), max_ns_);
  if (index == kAllBins - 1) return max_ns_;
  const double edge =
      static_cast<double>(range_ns()) *
      std::exp2(static_cast<double>(index - kBinCount + 1) / kOverflowBinsPerOctave);
  return std::min(static_cast<std::int64_t>(std::ceil(edge)), max_ns_);
}

void LatencyHistogram::add(std::int64_t duration_ns) noexcept {
  const std::int64_t value = std::max<std::int64_t>(duration_ns, 0);
  ++bins_[static_cast<std::size_t>(index_of(value, bin_width_ns_))];
  ++count_;
  max_ns_ = std::max(max_ns_, value);
}

std::uint64_t LatencyHistogram::overflow_count() const noexcept {
  std::uint64_t n = 0;
  for (int i = 0; i < kOverflowBinCount; ++i) n += overflow_bin(i);
  return n;
}

std::int64_t LatencyHistogram::percentile(double q) const noexcept {
  if (count_ == 0) return 0;
  const double clamped = std::clamp(q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_))));
  std::uint64_t cumulative = 0;
  for (int i = 0; i < kAllBins; ++i) {
    cumulative += bins_[static_cast<std::size_t>(i)];
    if (cumulative >= rank) return upper_edge(i);
  }
  return max_ns_;
}

LatencyHistogram LatencyHistogram::since(const LatencyHistogram& earlier) const noexcept {
  LatencyHistogram window(bin_width_ns_);
  int highest = -1;
  for (int i = 0; i < kAllBins; ++i) {
    const auto index = static_cast<std::size_t>(i);
    const std::uint64_t before = earlier.bins_[index];
    window.bins_[index] = bins_[index] > before ? bins_[index] - before : 0;
    window.count_ += window.bins_[index];
    if (window.bins_[index] > 0) highest = i;
  }
  // The window's bound: the highest bin it gained, on this histogram's maximum.
  window.max_ns_ = highest < 0 ? 0 : upper_edge(highest);
  return window;
}

}  // namespace isa::rt
