// The DDS side of isa-record, on the isa::idl RAII layer: readers of Telemetry and Status
// (QoS from the one table) and one waitset that wakes when either holds samples or when
// stop() is called from another thread.
#pragma once

#include <atomic>
#include <cstddef>

#include "isa/idl/dds.hpp"

namespace isa::record {

class DdsSubscription {
 public:
  explicit DdsSubscription(dds_domainid_t domain);

  // Blocks until samples are waiting, stop() is called or the timeout passes. Throws
  // DdsError on a DDS failure.
  void wait(dds_duration_t timeout_ns);
  // Thread-safe: wakes wait() and makes stopped() true.
  void stop();
  bool stopped() const { return stopped_.load(); }

  // Take everything waiting, in batches of the readers' capacity, and call f(sample).
  template <class F>
  void take_status(F&& f) {
    take_all(status_reader_, f);
  }
  template <class F>
  void take_telemetry(F&& f) {
    take_all(telemetry_reader_, f);
  }

 private:
  template <class T, class F>
  static void take_all(idl::Reader<T>& reader, F& f) {
    for (;;) {
      const dds_return_t n = reader.take();
      if (n < 0) throw idl::DdsError(n, "dds_take");
      reader.for_each_valid([&](const T& sample, const dds_sample_info_t&) { f(sample); });
      if (static_cast<std::size_t>(n) < reader.capacity()) return;
    }
  }

  idl::Participant participant_;
  idl::Topic<isa_v1_Telemetry> telemetry_topic_;
  idl::Topic<isa_v1_Status> status_topic_;
  idl::Reader<isa_v1_Telemetry> telemetry_reader_;
  idl::Reader<isa_v1_Status> status_reader_;
  idl::GuardCondition stop_condition_;
  idl::WaitSet waitset_;
  std::atomic<bool> stopped_{false};
};

}  // namespace isa::record
