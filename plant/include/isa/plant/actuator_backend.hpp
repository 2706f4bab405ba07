// The one place where a closed loop meets an actuator, real or simulated (the simulated
// plant, the ISA link over UDP, a fault-injecting wrapper for tests). Shaped after
// ros2_control's hardware interface: a lifecycle (configure / activate / deactivate) off the
// RT thread, and read / write on it, each returning what happened rather than throwing.
//
// RT rules for read() and write(), in every implementation:
//  - never block: a link uses non-blocking I/O, or its own I/O thread feeding a latest-value
//    mailbox that read() takes from and write() puts into;
//  - never allocate, never lock, never log; bounded time;
//  - catch-up after a late wake-up is the backend's business: the loop calls read() once
//    per cycle with the time it runs at. The simulated plant integrates the periods up to
//    that time (its time stays exact); a link sends only the newest command, never a burst
//    of stale ones.
// The frame is the sensors' (Table 4) plus what a link adds: when it was received, the
// device's sequence number and the device's status word.
#pragma once

#include <cstdint>
#include <string_view>

#include "isa/plant/sensor_frame.hpp"

namespace isa::plant {

// What a read() found. Fresh: a new frame. Stale: no new frame since the last read (the
// previous one is returned again). Lost: no new frame, and the link knows one was due and did
// not come (nothing for longer than the device's frame period). DeviceFault: a frame came
// whose status word says the device has faulted. Each frame a link misses is reported once:
// by a kLost read, or in the frames_lost of the next frame that comes (a gap in the device's
// sequence), never both, so a loop can count kLost reads plus frames_lost.
enum class ReadStatus : std::uint8_t { kFresh, kStale, kLost, kDeviceFault };

// Lifecycle results (ros2_control's return_type).
enum class BackendResult : std::uint8_t { kOk, kError };

struct BackendFrame {
  SensorFrame sensors;
  std::int64_t receipt_ns = 0;        // when the frame reached this host (loop clock)
  std::uint32_t device_sequence = 0;  // the device's frame counter (simulated: the period)
  std::uint32_t device_status = 0;    // the device's status word (0: healthy)
  std::uint32_t frames_lost = 0;      // frames the link knows it missed before this one
};

class ActuatorBackend {
 public:
  virtual ~ActuatorBackend() = default;

  // ---- lifecycle (not RT) ----
  // Checks the parameters, opens what is needed. kError: error() says why.
  virtual BackendResult configure() = 0;
  // Starts the exchange; after kOk the first read() may return a frame.
  virtual BackendResult activate() = 0;
  // Stops the exchange with the valve at null.
  virtual void deactivate() = 0;
  // The last lifecycle or device error, for people ("" if none). Static or backend-owned.
  virtual std::string_view error() const = 0;

  // ---- RT ----
  // The newest frame at `now_ns` into `frame` (left as it was for kLost). Before a successful
  // activate() and after deactivate(): kLost (there is no exchange).
  virtual ReadStatus read(std::int64_t now_ns, BackendFrame& frame) = 0;
  // The spool position demand x_sd [m] from `now_ns` on; clamped to the spool range, and a
  // non-finite value is taken as valve null (0).
  virtual void write(double spool_demand_m, std::int64_t now_ns) = 0;

  // The device's frame period (the simulated plant: its control period).
  virtual double control_period_s() const = 0;
};

}  // namespace isa::plant
