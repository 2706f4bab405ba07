// LatencyHistogram: a fixed-bin histogram of durations in nanoseconds (wake-up latencies of
// the periodic loop). kBinCount linear bins of bin_width_ns; the last bin also takes every
// value beyond the range. It also keeps the exact maximum, so percentiles that fall in the
// overflow bin are still bounded.
//
// Percentiles are conservative: percentile(q) is the upper edge of the bin that holds the
// sample of rank ceil(q * count), clipped to the observed maximum, so the true quantile lies
// within one bin width below the reported value.
//
// RT-safety: add() is RT-safe (no allocation). percentile() is for the non-RT reader, on a
// copy. Trivially copyable, so a copy travels through LatestValue.
#pragma once

#include <array>
#include <cstdint>

namespace isa::rt {

class LatencyHistogram {
 public:
  static constexpr int kBinCount = 256;

  // @pre bin_width_ns > 0 (values <= 0 are taken as 1).
  explicit LatencyHistogram(std::int64_t bin_width_ns = 1000) noexcept;

  // RT-safe. Negative durations (a wake-up before its time) count in bin 0.
  void add(std::int64_t duration_ns) noexcept;

  // q in [0, 1]; 0 when empty.
  std::int64_t percentile(double q) const noexcept;
  // The samples added after `earlier` (a copy of this histogram taken before, same bin
  // width): a window for percentiles that do not freeze over a months-long run. Its maximum
  // is the upper edge of the highest bin that gained a sample, clipped to this maximum.
  LatencyHistogram since(const LatencyHistogram& earlier) const noexcept;

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t max_ns() const noexcept { return max_ns_; }
  std::int64_t bin_width_ns() const noexcept { return bin_width_ns_; }
  // Upper end of the bins' range; values at or above it are in the last bin.
  std::int64_t range_ns() const noexcept { return bin_width_ns_ * kBinCount; }
  std::uint64_t bin(int index) const noexcept { return bins_[static_cast<std::size_t>(index)]; }

 private:
  std::array<std::uint64_t, kBinCount> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
  std::int64_t bin_width_ns_;
};

}  // namespace isa::rt
