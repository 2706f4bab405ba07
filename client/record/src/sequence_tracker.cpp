#include "isa/record/sequence_tracker.hpp"

namespace isa::record {

void SequenceTracker::observe(std::uint64_t sequence_number) {
  if (stats_.samples > 0) {
    if (sequence_number > next_) {
      ++stats_.gaps;
      stats_.lost += sequence_number - next_;
    } else if (sequence_number + 1 < next_) {
      ++stats_.restarts;
      if (sequence_number > kFirstSequenceNumber) {  // the new run's first samples went missing
        ++stats_.gaps;
        stats_.lost += sequence_number - kFirstSequenceNumber;
      }
    } else if (sequence_number + 1 == next_) {
      ++stats_.restarts;  // a repeat
    }
  }
  ++stats_.samples;
  next_ = sequence_number + 1;
}

}  // namespace isa::record
