// Telemetry of one, several or all actuators (isa.idl Telemetry: 1 kHz per actuator,
// best-effort, keep-last 32 per actuator in the reader, so take at least every ~30 ms):
//
//   isa::client::TelemetrySubscription telemetry(client);          // all actuators
//   while (running) {
//     if (!telemetry.wait(100ms)) continue;                         // waitset, no polling
//     for (std::span<const isa_v2_Telemetry> batch = telemetry.take(); !batch.empty();
//          batch = telemetry.take())
//       for (const isa_v2_Telemetry& t : batch) use(t);
//   }
//
// take() copies into a buffer allocated at construction: allocation-free (tested), no throw.
// interrupt() may be called from another thread (a signal-handling one) to end a wait().
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "isa/client/client.hpp"
#include "isa/idl/dds.hpp"

namespace isa::client {

class TelemetrySubscription {
 public:
  static constexpr std::size_t kDefaultBatch = 256;

  // actuator_ids empty: every actuator on the domain. Not real-time: creates the reader.
  TelemetrySubscription(const Client& client, std::vector<std::uint32_t> actuator_ids = {},
                        std::size_t batch = kDefaultBatch);
  ~TelemetrySubscription();
  TelemetrySubscription(const TelemetrySubscription&) = delete;
  TelemetrySubscription& operator=(const TelemetrySubscription&) = delete;

  // Waits for a service's telemetry writer; false on timeout.
  bool wait_for_service(std::chrono::nanoseconds timeout) const;

  // Blocks until samples are waiting (true), or the timeout passed or interrupt() was called
  // (false). Throws ClientError on a DDS failure.
  bool wait(std::chrono::nanoseconds timeout);
  // Thread-safe. Wakes wait() now and makes every later wait() return false at once.
  void interrupt();
  bool interrupted() const;

  // Up to `batch` waiting samples of the selected actuators, oldest first per actuator, valid
  // until the next take(); empty when none is waiting. Call again until empty to drain.
  std::span<const isa_v2_Telemetry> take();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isa::client
