// A test backend: a decorator around any ActuatorBackend that spoils its frames as a bad link
// or a failing device would, on a seeded deterministic schedule and at scripted cycles, so the
// loop's link checks (supervision::LinkCheck) and sensor checks can be tested against what was
// injected (counts()).
//
// One read() is one cycle (cycle 0: the first read after activate()). Every cycle the wrapped
// backend is read first (a simulated plant keeps its time), its frame goes into a history ring,
// and then the faults in effect for the cycle act on what the loop gets:
//  - drop: the frame that came is thrown away; read() returns kStale with the previous frame,
//    and the next frame that gets through carries the drops in frames_lost (its
//    device_sequence shows the gap, as a real link sees it);
//  - delay (by d cycles): the loop gets the frame of d cycles ago with its old receipt time;
//    when a delay starts no newer frame is due for d cycles (kStale), when it ends the newest
//    frame comes at once (the ones in between were superseded, not lost: frames_lost 0);
//  - freeze: frames keep coming (sequence and time_s advance) but their measurements repeat,
//    bit-identically, those of the last frame before the freeze;
//  - corrupt: one channel of the frame NaN (kCorruptNonFinite) or kOutOfRangeValue
//    (kCorruptOutOfRange); the link cannot tell, so the read is kFresh;
//  - device fault: the frame's status word gets the fault's bits; read() returns kDeviceFault;
//  - link loss: kLost every read, the frame left as it was; the frames of the outage are
//    reported by those kLost reads only (not again in frames_lost).
// Each missed frame is reported once: by a kLost read or in the frames_lost of a later frame.
// Only the frames are faulted: write() always reaches the wrapped backend (the uplink is not
// modelled), so a test sees the safe command the loop sends on a link fault take effect.
//
// The random schedule draws the same number of values every cycle, so it depends on the seed
// and the cycle only (not on the wrapped backend's statuses). RT: read() and write() allocate
// nothing (the history is a fixed ring), never block and take bounded time (the script is
// scanned once per read; keep it short). Construction and activate() are not RT.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

#include "isa/config/field_visitor.hpp"
#include "isa/plant/actuator_backend.hpp"

namespace isa::plant {

// The channel's value in `sensors`.
double& channel_value(SensorFrame& sensors, SensorChannel channel);

enum class InjectedFault : std::uint8_t {
  kDrop,
  kDelay,
  kFreeze,
  kCorruptNonFinite,
  kCorruptOutOfRange,
  kDeviceFault,
  kLinkLoss,
};

// A fault at a given cycle for a number of cycles (tests).
struct ScriptedFault {
  InjectedFault kind = InjectedFault::kDrop;
  std::uint64_t first_cycle = 0;  // the read it starts at (0: the first after activate())
  std::uint64_t cycles = 1;       // how many reads it lasts (>= 1)
  int delay_cycles = 1;           // kDelay: how old the frames are, [1, kMaxDelayCycles]
  SensorChannel channel = SensorChannel::kPosition;  // kCorrupt*: the channel
  std::uint32_t device_status = 1;                   // kDeviceFault: the bits set (non-zero)
};

// What the injector did since activate(). For a wrapped backend whose reads are all kFresh
// (a simulated plant read once per period), a loop should see: stale reads == stale, lost
// frames == lost + dropped (once a frame has come after the last drop), device faults ==
// device_faults.
struct InjectionCounts {
  std::uint64_t reads = 0;
  std::uint64_t dropped = 0;        // frames thrown away (reported in a later frames_lost)
  std::uint64_t stale = 0;          // reads made kStale (a drop, or a delay holding frames back)
  std::uint64_t delayed = 0;        // frames delivered older than the newest one (a delay)
  std::uint64_t frozen = 0;         // frames delivered with frozen measurements
  std::uint64_t corrupted = 0;      // frames delivered with a corrupted channel
  std::uint64_t device_faults = 0;  // reads made kDeviceFault
  std::uint64_t lost = 0;           // reads made kLost (link loss)
};

class FaultInjectingBackend final : public ActuatorBackend {
 public:
  static constexpr int kMaxDelayCycles = 128;
  // A corrupted channel's out-of-range value: beyond every sensor's range in its SI unit.
  static constexpr double kOutOfRangeValue = -1e9;
  // The status bits a random device fault sets.
  static constexpr std::uint32_t kRandomDeviceStatus = 1;

  // The random schedule. Rates are probabilities per cycle in [0, 1]; durations in cycles.
  // A burst (delay, freeze, link loss) starts with its rate in a cycle where none of its kind
  // runs. All rates 0 (the default): the injector passes everything through.
  struct Params {
    int seed = 1;
    double drop_rate = 0.0;          // a frame is dropped
    double corrupt_rate = 0.0;       // a channel (drawn) is corrupted, NaN or out of range (drawn)
    double device_fault_rate = 0.0;  // the frame's status word gets kRandomDeviceStatus
    double delay_rate = 0.0;
    int delay_cycles = 10;  // how old delayed frames are
    int delay_duration_cycles = 100;
    double freeze_rate = 0.0;
    int freeze_duration_cycles = 100;
    double link_loss_rate = 0.0;
    int link_loss_duration_cycles = 100;

    void describe(config::FieldVisitor& visitor);
    // Throws config::ConfigError naming the field, its value and the allowed range.
    void validate() const;
  };

  // Wraps `inner` (which must outlive this). Throws config::ConfigError if `params` or an
  // event of `script` is out of range (naming "script[i].field").
  FaultInjectingBackend(ActuatorBackend& inner, const Params& params,
                        std::vector<ScriptedFault> script = {});

  // ActuatorBackend. activate() restarts the schedule (cycle 0, the seed), the history and
  // the counts, then activates the wrapped backend.
  BackendResult configure() override { return inner_.configure(); }
  BackendResult activate() override;
  void deactivate() override { inner_.deactivate(); }
  std::string_view error() const override { return inner_.error(); }
  ReadStatus read(std::int64_t now_ns, BackendFrame& frame) override;
  void write(double spool_demand_m, std::int64_t now_ns) override {
    inner_.write(spool_demand_m, now_ns);
  }
  double control_period_s() const override { return inner_.control_period_s(); }

  const InjectionCounts& counts() const { return counts_; }
  std::uint64_t cycle() const { return cycle_; }
  const Params& params() const { return params_; }

 private:
  // The faults in effect in one cycle.
  struct Active {
    bool drop = false;
    bool freeze = false;
    bool link_loss = false;
    int delay_cycles = 0;  // 0: none
    bool corrupt = false;
    bool corrupt_non_finite = false;
    SensorChannel channel = SensorChannel::kPosition;
    std::uint32_t device_status = 0;  // 0: none
  };
  // The newest frame the wrapped backend had given at a cycle, numbered by how many new
  // frames came up to it, with the status it came with (kFresh or kDeviceFault).
  struct Entry {
    BackendFrame frame;
    ReadStatus status = ReadStatus::kFresh;
    std::uint64_t number = 0;  // 0: no frame yet
  };
  // A random burst: the cycle it ends at (exclusive).
  struct Burst {
    std::uint64_t end = 0;
    bool runs(std::uint64_t cycle) const { return cycle < end; }
  };

  Active scheduled(std::uint64_t cycle);
  double uniform();
  void start_burst(Burst& burst, double rate, int duration_cycles, std::uint64_t cycle);
  ReadStatus stale(BackendFrame& frame) const;
  ReadStatus deliver(const Entry& source, const Active& active, BackendFrame& frame);

  ActuatorBackend& inner_;
  Params params_;
  std::vector<ScriptedFault> script_;
  std::mt19937_64 random_;
  Burst delay_burst_;
  Burst freeze_burst_;
  Burst loss_burst_;
  Entry newest_;                                      // the wrapped backend's newest frame
  std::array<Entry, kMaxDelayCycles + 1> history_{};  // newest_ at each cycle, a ring
  std::uint64_t cycle_ = 0;
  std::uint64_t consumed_number_ = 0;  // the newest frame delivered, dropped or lost
  std::uint32_t pending_lost_ = 0;     // drops not yet reported
  BackendFrame delivered_;             // the last frame the loop got
  bool have_delivered_ = false;
  SensorFrame frozen_sensors_;  // the measurements a freeze repeats
  bool freezing_ = false;
  InjectionCounts counts_;
};

}  // namespace isa::plant
