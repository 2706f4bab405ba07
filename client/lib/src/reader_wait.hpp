// Blocks the calling (non-RT) thread on a waitset until a reader holds samples, an attached
// guard condition triggers, or a deadline passes. No polling.
#pragma once

#include <chrono>

#include "isa/idl/dds.hpp"

namespace isa::client {

using Clock = std::chrono::steady_clock;

class ReaderWait {
 public:
  ReaderWait(const idl::Participant& participant, dds_entity_t reader);
  ~ReaderWait();
  ReaderWait(const ReaderWait&) = delete;
  ReaderWait& operator=(const ReaderWait&) = delete;

  // Also wake on `condition` (a guard condition).
  void attach(dds_entity_t condition);
  // True when something triggered, false when the deadline passed. Throws ClientError on a
  // DDS failure.
  bool wait_until(Clock::time_point deadline);

 private:
  idl::WaitSet waitset_;
  dds_entity_t read_condition_;
};

// Nanoseconds from now to `deadline` (0 if it passed).
dds_duration_t remaining_ns(Clock::time_point deadline);

}  // namespace isa::client
