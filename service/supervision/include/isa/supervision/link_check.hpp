// The loop's check of its backend link, every cycle after the backend's read(): what came
// (plant::ReadStatus and the BackendFrame), counted, and the backend-link fault
// (service::Fault::kBackendLink) while one of its causes is present:
//  - no fresh frame for max_missed_frames of the device's frame periods in a row (kStale and
//    kLost reads; a kDeviceFault read is a frame, so the link is alive);
//  - a frame whose device status word says the device faulted (kDeviceFault), at once.
// Each cause clears as soon as it goes (fault_monitor.hpp's rule; the state machine latches
// the fault): the first kFresh frame ends both. RT-safe except the constructor.
//
// The device's frame period may be a whole multiple of the loop's (a link streaming at 1 kHz
// to a 10 kHz loop has 9 stale reads per frame, normally): a frame is missed only when
// `cycles_per_frame` cycles pass without one, so the limit in cycles is max_missed_frames x
// cycles_per_frame.
//
// The default, 10 frames: the ISA samples its sensors and runs its loops at 10 kHz (paper
// Sec. 5, Table 4) and the simulated plant sends a frame every 100 us control period, so 10
// frames are 1 ms: one encoder sample period (1 kHz), in which the piston moves at most
// 0.45 mm at its 450 mm/s no-load full-spool velocity (reference/isa-parameters.md), while the
// loop acts on a frozen picture; a fifth of position_stale_time_s (5 ms). The references give
// no device watchdog to match. A late wake-up of the loop does not count: the simulated plant
// catches up in read() and a link's latest-value mailbox holds the newest frame, so the late
// cycle reads kFresh. A few lost UDP datagrams in a row (a link's usual trouble) stay below it.
#pragma once

#include <cstdint>
#include <string_view>

#include "isa/config/field_visitor.hpp"
#include "isa/plant/actuator_backend.hpp"
#include "isa/service/fault.hpp"
#include "isa/supervision/reason_text.hpp"

namespace isa::supervision {

class LinkCheck {
 public:
  struct Params {
    int max_missed_frames = 10;  // consecutive frame periods without a fresh frame: fault

    void describe(config::FieldVisitor& visitor);
    // Throws config::ConfigError naming the field, its value and the allowed range.
    void validate() const;
  };

  // What the link brought since construction or reset().
  struct Counts {
    std::uint64_t cycles = 0;
    std::uint64_t fresh = 0;          // kFresh reads
    std::uint64_t stale = 0;          // kStale reads
    std::uint64_t lost_reads = 0;     // kLost reads
    std::uint64_t frames_lost = 0;    // kLost reads plus the frames_lost the frames reported
    std::uint64_t device_faults = 0;  // kDeviceFault reads
  };

  // Not RT-safe: throws config::ConfigError on bad params, or if a period is not positive
  // and finite. `frame_period_s`: the backend's control_period_s(); `cycle_period_s`: the
  // loop's period (the frame period, rounded to whole cycles, at least one).
  LinkCheck(const Params& params, double frame_period_s, double cycle_period_s);

  // RT-safe. One cycle: the read's status, the frame it left (for kLost: the last one) and
  // the loop's time. Returns kBackendLink while a cause is present, else 0.
  service::FaultSet step(plant::ReadStatus status, const plant::BackendFrame& frame,
                         std::int64_t now_ns);
  // RT-safe: back to the constructed state (counts, ages and causes); call it when the
  // backend is activated again.
  void reset();

  service::FaultSet present() const { return present_; }
  // Why the fault is present ("" when it is not), set when it came, e.g.
  // "backend link: no fresh frame for 10 frame periods of 100 us (limit 10)" or
  // "backend link: device status 0x24 (device fault)".
  std::string_view reason() const { return reason_.view(); }

  const Counts& counts() const { return counts_; }
  // Cycles in a row without a fresh frame, now; the limit they fault at.
  std::int64_t missed_cycles() const { return missed_cycles_; }
  std::int64_t limit_cycles() const { return limit_cycles_; }
  int cycles_per_frame() const { return cycles_per_frame_; }
  // The age of the newest frame (now - its receipt time) at the last step, and the largest
  // age seen; 0 before the first frame.
  std::int64_t frame_age_ns() const { return frame_age_ns_; }
  std::int64_t max_frame_age_ns() const { return max_frame_age_ns_; }
  const Params& params() const { return params_; }

 private:
  void describe_missed();
  void describe_device(std::uint32_t status_word);

  Params params_;
  double frame_period_s_;
  int cycles_per_frame_;
  std::int64_t limit_cycles_;
  Counts counts_;
  std::int64_t missed_cycles_ = 0;
  bool device_fault_ = false;
  bool have_frame_ = false;
  std::int64_t receipt_ns_ = 0;
  std::int64_t frame_age_ns_ = 0;
  std::int64_t max_frame_age_ns_ = 0;
  service::FaultSet present_ = 0;
  ReasonText reason_;
};

}  // namespace isa::supervision
