// LatencyHistogram: a fixed-bin histogram of durations in nanoseconds (wake-up latencies and
// execution times of the periodic loop). kBinCount linear bins of bin_width_ns cover
// [0, range_ns()); beyond the range, kOverflowBinCount geometric bins, each 2^(1/4) (19%)
// wider than the one before, cover [range, 2^16 range) (4 periods of wake-up latency: 6.5 ms
// up to 26 s); the last of them also takes every value beyond. It also keeps the exact
// all-time maximum.
//
// Percentiles are conservative: percentile(q) is the upper edge of the bin that holds the
// sample of rank ceil(q * count), clipped to the observed maximum, so the true quantile lies
// within one bin (a linear bin width, or 19% beyond the range) below the reported value.
//
// Windows: since(earlier) describes only the samples added after `earlier`; its maximum is
// the upper edge of the highest bin that gained a sample, clipped to the all-time maximum.
// The geometric overflow bins keep that bound within 19% of the window's true maximum even
// after a far larger sample earlier (one open last bin would report the all-time maximum in
// every later window that has a sample beyond the range).
//
// RT-safety: add() is RT-safe (no allocation). percentile() is for the non-RT reader, on a
// copy. Trivially copyable, so a copy travels through LatestValue.
#pragma once

#include <array>
#include <cstdint>

namespace isa::rt {

class LatencyHistogram {
 public:
  static constexpr int kBinCount = 256;         // linear, over [0, range_ns())
  static constexpr int kOverflowBinCount = 64;  // geometric, 4 per octave beyond the range
  static constexpr int kOverflowBinsPerOctave = 4;

  // @pre bin_width_ns > 0 (values <= 0 are taken as 1).
  explicit LatencyHistogram(std::int64_t bin_width_ns = 1000) noexcept;

  // RT-safe. Negative durations (a wake-up before its time) count in bin 0.
  void add(std::int64_t duration_ns) noexcept;

  // q in [0, 1]; 0 when empty.
  std::int64_t percentile(double q) const noexcept;
  // The samples added after `earlier` (a copy of this histogram taken before, same bin
  // width): a window for percentiles and a maximum that do not freeze over a long run.
  LatencyHistogram since(const LatencyHistogram& earlier) const noexcept;

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t max_ns() const noexcept { return max_ns_; }
  std::int64_t bin_width_ns() const noexcept { return bin_width_ns_; }
  // Upper end of the linear bins' range; values at or above it are in the overflow bins.
  std::int64_t range_ns() const noexcept { return bin_width_ns_ * kBinCount; }
  // Linear bin `index` in [0, kBinCount).
  std::uint64_t bin(int index) const noexcept { return bins_[static_cast<std::size_t>(index)]; }
  // Overflow bin `index` in [0, kOverflowBinCount).
  std::uint64_t overflow_bin(int index) const noexcept {
    return bins_[static_cast<std::size_t>(kBinCount + index)];
  }
  // Samples at or beyond range_ns().
  std::uint64_t overflow_count() const noexcept;

 private:
  static constexpr int kAllBins = kBinCount + kOverflowBinCount;
  static int index_of(std::int64_t value, std::int64_t bin_width_ns) noexcept;
  // The upper edge of bin `index` (the last one: open, the maximum).
  std::int64_t upper_edge(int index) const noexcept;

  std::array<std::uint64_t, kAllBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
  std::int64_t bin_width_ns_;
};

}  // namespace isa::rt
