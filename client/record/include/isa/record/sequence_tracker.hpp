// Sequence-gap counting for one actuator's Telemetry stream (sequence_number +1 per sample).
//
// The first sample starts the count. A jump forward by k + 1 is one gap of k lost samples. A
// sequence number that goes back is a restart (the service restarted and numbers again from
// 1): counted on its own, never as a huge gap; the samples of the new run before the first one
// seen (1 .. s-1) are lost, one gap. A repeat of the last number is counted as a restart
// without loss. The count goes on from the new number.
#pragma once

#include <cstdint>

namespace isa::record {

struct SequenceStats {
  std::uint64_t samples = 0;   // samples observed
  std::uint64_t lost = 0;      // samples missing inside the observed runs
  std::uint64_t gaps = 0;      // places where samples went missing
  std::uint64_t restarts = 0;  // times the sequence went back (or repeated)
};

class SequenceTracker {
 public:
  void observe(std::uint64_t sequence_number);
  const SequenceStats& stats() const { return stats_; }

 private:
  SequenceStats stats_;
  std::uint64_t next_ = 0;  // the sequence number expected next (valid once samples > 0)

 public:
  // The service numbers each run's telemetry from this (actuator.cpp: ++sequence).
  static constexpr std::uint64_t kFirstSequenceNumber = 1;
};

}  // namespace isa::record
