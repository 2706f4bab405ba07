#include "service.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <thread>
#include <type_traits>

#include "actuator.hpp"
#include "actuator_supervisor.hpp"
#include "conflict_monitor.hpp"
#include "isa/idl/bounded_text.hpp"
#include "isa/idl/dds.hpp"
#include "isa/idl/v1_compat.hpp"
#include "isa/rt/clock.hpp"
#include "isa/rt/periodic_loop.hpp"
#include "isa/rt/spsc_ring.hpp"
#include "isa/rt/wakeup.hpp"
#include "qos_mismatch_monitor.hpp"
#include "telemetry_message.hpp"

namespace isa::daemon {

namespace {

constexpr std::size_t kTelemetryRingSize = 4096;
using TelemetryRing = rt::SpscRing<TelemetrySample, kTelemetryRingSize>;
constexpr std::int64_t kStatusPeriod_ns = 500'000'000;
// SIGTERM/SIGINT: how long ACTIVE actuators get to decelerate to HOLD before DISABLE.
constexpr std::int64_t kShutdownStop_ns = 2'000'000'000;
// A wake-up this late is a loop stall (counted in Status; on a hardware backend an
// rt_overrun beyond rt.max_stall_s): ten 10 kHz periods, far beyond the scheduling jitter of
// a loaded host (late wake-ups of one or two periods are common there), and short enough to
// count a stall that would cost the plant a full encoder period.
constexpr std::int64_t kStallThreshold_ns = 1'000'000;

rt::LoopConfig loop_config(const service::RtOptions& rt) {
  rt::LoopConfig config;
  config.period_ns = std::llround(rt.period_s * 1e9);
  config.late_policy = rt.late_policy;
  // catch_up promises exact plant time: run up to 20 ms of missed periods back to back (a
  // stall on a loaded, non-RT machine), so the controller is not held open-loop for them.
  config.max_catch_up_cycles =
      static_cast<std::uint32_t>(std::clamp(std::llround(0.02 / rt.period_s), 3LL, 1000LL));
  config.use_fifo = rt.priority > 0;
  config.fifo_priority = rt.priority > 0 ? rt.priority : 1;
  config.lock_memory = rt.lock_memory;
  config.cpu = rt.cpu;
  config.stall_threshold_ns = kStallThreshold_ns;
  return config;
}

// Takes every sample waiting on `reader`, in batches of its capacity, and calls
// f(sample, info) for each (valid or not).
template <class T, class F>
void drain(idl::Reader<T>& reader, F&& f) {
  while (reader.take() > 0) {
    for (std::size_t i = 0; i < reader.count(); ++i) f(reader.sample(i), reader.info(i));
    if (reader.count() < reader.capacity()) break;
  }
}

// Network input can arrive at any rate: a kind of warning is logged at most once a second.
class RateLimitedWarning {
 public:
  template <class... Args>
  void operator()(spdlog::format_string_t<Args...> format, Args&&... args) {
    const std::int64_t now = rt::monotonic_now_ns();
    if (now - last_ns_ < 1'000'000'000) {
      ++suppressed_;
      return;
    }
    if (suppressed_ > 0) spdlog::warn("({} similar warnings suppressed)", suppressed_);
    suppressed_ = 0;
    last_ns_ = now;
    spdlog::warn(format, std::forward<Args>(args)...);
  }

 private:
  std::int64_t last_ns_ = -2'000'000'000;
  std::uint64_t suppressed_ = 0;
};

// The C types of one interface version's topics.
struct V1 {
  using Telemetry = isa_v1_Telemetry;
  using Status = isa_v1_Status;
  using StateCommand = isa_v1_StateCommand;
  using StateCommandResult = isa_v1_StateCommandResult;
  using Setpoint = isa_v1_Setpoint;
  using TuningRequest = isa_v1_TuningRequest;
  using TuningResult = isa_v1_TuningResult;
  using OwnershipRequest = isa_v1_OwnershipRequest;
  using OwnershipStatus = isa_v1_OwnershipStatus;
  using MotionCommand = isa_v1_MotionCommand;
  using MotionResult = isa_v1_MotionResult;
};
struct V2 {
  using Telemetry = isa_v2_Telemetry;
  using Status = isa_v2_Status;
  using StateCommand = isa_v2_StateCommand;
  using StateCommandResult = isa_v2_StateCommandResult;
  using Setpoint = isa_v2_Setpoint;
  using TuningRequest = isa_v2_TuningRequest;
  using TuningResult = isa_v2_TuningResult;
  using OwnershipRequest = isa_v2_OwnershipRequest;
  using OwnershipStatus = isa_v2_OwnershipStatus;
  using MotionCommand = isa_v2_MotionCommand;
  using MotionResult = isa_v2_MotionResult;
};

// Every topic of one interface version, on the service's participant.
template <class V>
struct Endpoints {
  explicit Endpoints(const idl::Participant& participant) : participant(participant) {}

  const idl::Participant& participant;
  idl::Topic<typename V::Telemetry> telemetry_topic{participant};
  idl::Topic<typename V::Status> status_topic{participant};
  idl::Topic<typename V::StateCommand> state_command_topic{participant};
  idl::Topic<typename V::StateCommandResult> state_result_topic{participant};
  idl::Topic<typename V::Setpoint> setpoint_topic{participant};
  idl::Topic<typename V::TuningRequest> tuning_topic{participant};
  idl::Topic<typename V::TuningResult> tuning_result_topic{participant};
  idl::Topic<typename V::OwnershipRequest> ownership_topic{participant};
  idl::Topic<typename V::OwnershipStatus> ownership_status_topic{participant};
  idl::Topic<typename V::MotionCommand> motion_topic{participant};
  idl::Topic<typename V::MotionResult> motion_result_topic{participant};
  idl::Writer<typename V::Telemetry> telemetry{participant, telemetry_topic};
  idl::Writer<typename V::Status> status{participant, status_topic};
  idl::Writer<typename V::StateCommandResult> state_result{participant, state_result_topic};
  idl::Writer<typename V::TuningResult> tuning_result{participant, tuning_result_topic};
  idl::Writer<typename V::OwnershipStatus> ownership_status{participant, ownership_status_topic};
  idl::Writer<typename V::MotionResult> motion_result{participant, motion_result_topic};
  idl::Reader<typename V::StateCommand> state_commands{participant, state_command_topic, 16};
  idl::Reader<typename V::Setpoint> setpoints{participant, setpoint_topic, 64};
  idl::Reader<typename V::TuningRequest> tuning_requests{participant, tuning_topic, 16};
  idl::Reader<typename V::OwnershipRequest> ownership_requests{participant, ownership_topic, 16};
  idl::Reader<typename V::MotionCommand> motion_commands{participant, motion_topic, 16};

  // Every request reader: each wakes the command loop.
  std::vector<dds_entity_t> request_readers() const {
    return {state_commands.handle(), setpoints.handle(), tuning_requests.handle(),
            ownership_requests.handle(), motion_commands.handle()};
  }
};

// Other services' Status (ignore-local: never this service's own), for the id-conflict
// check. Its own topic entity: v1 is read whether or not this service publishes it.
template <class Status>
struct OtherStatus {
  explicit OtherStatus(const idl::Participant& participant)
      : topic(participant), reader(participant, topic, 16, idl::LocalSamples::kIgnore) {}

  idl::Topic<Status> topic;
  idl::Reader<Status> reader;
};

// The all-stop (v2 only): any client, no claim.
struct AllStopEndpoints {
  explicit AllStopEndpoints(const idl::Participant& participant) : participant(participant) {}

  const idl::Participant& participant;
  idl::Topic<isa_v2_AllStop> topic{participant};
  idl::Topic<isa_v2_AllStopResult> result_topic{participant};
  idl::Reader<isa_v2_AllStop> requests{participant, topic, 16};
  idl::Writer<isa_v2_AllStopResult> results{participant, result_topic};
};

// The service's DDS side: v2 always, v1 beside it unless the configuration turns it off.
struct Dds {
  Dds(dds_domainid_t domain, bool publish_v1) : participant(domain), v2(participant) {
    if (publish_v1) v1.emplace(participant);
  }

  idl::Participant participant;
  Endpoints<V2> v2;
  std::optional<Endpoints<V1>> v1;
  AllStopEndpoints all_stop{participant};
  OtherStatus<isa_v2_Status> other_status_v2{participant};
  OtherStatus<isa_v1_Status> other_status_v1{participant};
  idl::GuardCondition guard{participant};

  // Every reader that wakes the command loop.
  std::vector<dds_entity_t> readers() const {
    std::vector<dds_entity_t> all = v2.request_readers();
    if (v1) {
      const std::vector<dds_entity_t> v1_readers = v1->request_readers();
      all.insert(all.end(), v1_readers.begin(), v1_readers.end());
    }
    all.insert(all.end(), {all_stop.requests.handle(), other_status_v2.reader.handle(),
                           other_status_v1.reader.handle()});
    return all;
  }
};

// How the conflict check names another service from its Status.
std::string describe_other(const isa_v2_Status& status) {
  return "isa-service pid " + std::to_string(status.service_pid) + " on host " +
         std::string(status.service_host);
}
std::string describe_other(const isa_v1_Status&) {
  return "an older service (isa/v1 Status only: no host or pid)";
}

// The participant of a writer matched with `reader` (nullopt: not matched, e.g. gone).
std::optional<dds_guid_t> participant_of(dds_entity_t reader, dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer);
  if (endpoint == nullptr) return std::nullopt;
  const dds_guid_t participant = endpoint->participant_key;
  dds_builtintopic_free_endpoint(endpoint);
  return participant;
}

// Whether a participant has a writer matched with `reader`.
bool has_writer_on(dds_entity_t reader, const dds_guid_t& participant) {
  std::array<dds_instance_handle_t, 64> writers{};
  const dds_return_t n = dds_get_matched_publications(reader, writers.data(), writers.size());
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, writers.size()); ++i) {
    const std::optional<dds_guid_t> p = participant_of(reader, writers[i]);
    if (p && std::memcmp(p->v, participant.v, sizeof participant.v) == 0) return true;
  }
  return false;
}

// Which actuator ids a configuration hosts.
std::vector<std::uint32_t> hosted_ids(const service::ServiceConfig& config) {
  std::vector<std::uint32_t> ids;
  for (const service::ActuatorConfig& a : config.actuators)
    ids.push_back(static_cast<std::uint32_t>(a.id));
  return ids;
}

// A request of version V as the service handles it (v2).
template <class V, class Request>
auto as_v2(const Request& request) {
  if constexpr (std::is_same_v<V, V2>) {
    return request;
  } else {
    return idl::to_v2(request);
  }
}

// A v2 answer in the version (type Out) of the topic it goes to.
template <class Out, class In>
Out as_version(const In& answer) {
  if constexpr (std::is_same_v<Out, In>) {
    return answer;
  } else {
    return idl::to_v1(answer);
  }
}

// Which service this is, in Status: people and other services tell instances apart by it.
struct ServiceIdentity {
  std::string host;
  std::uint32_t pid = 0;
  std::uint64_t instance_id = 0;  // random per run, non-zero

  static ServiceIdentity of_this_process() {
    ServiceIdentity id;
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    id.host = host;
    id.pid = static_cast<std::uint32_t>(getpid());
    std::random_device random;
    while (id.instance_id == 0)
      id.instance_id = (static_cast<std::uint64_t>(random()) << 32) ^ random();
    return id;
  }
};

template <class T>
void write_or_warn(idl::Writer<T>& writer, const T& sample, const char* what) {
  const dds_return_t rc = writer.write(sample);
  if (rc < 0) spdlog::warn("{} write failed: {}", what, idl::error_text(rc));
}

}  // namespace

struct Service::Impl {
  Impl(service::ServiceConfig c, ServiceOptions o) : config(std::move(c)), options(o) {}

  service::ServiceConfig config;
  ServiceOptions options;
  // A source of another service's Status is gone once silent for the Status deadline.
  ConflictMonitor conflicts{
      hosted_ids(config),
      idl::qos_profile(idl::TopicKind::kStatus, idl::InterfaceVersion::kV2).deadline_ns};
  const ServiceIdentity identity = ServiceIdentity::of_this_process();
  std::vector<std::unique_ptr<Actuator>> actuators;
  std::vector<ActuatorSupervisor> supervisors;
  std::unique_ptr<TelemetryRing> ring = std::make_unique<TelemetryRing>();
  rt::Wakeup wakeup;
  std::atomic<std::uint64_t> telemetry_drops{0};
  std::atomic<bool> stop{false};
  std::atomic<bool> stop_telemetry{false};
  std::atomic<dds_entity_t> guard_handle{0};
  std::unique_ptr<rt::PeriodicLoop> loop;
  std::optional<Dds> dds;
  // RT side only: late wake-ups in a row (the rt_overrun fault).
  std::uint32_t consecutive_late = 0;
  // Loop statistics at the last two 2 Hz ticks: Status percentiles cover 0.5-1 s windows.
  rt::LoopStats window_start, window_next;
  RateLimitedWarning command_warning, setpoint_warning, ownership_warning;

  // ---- RT side ----------------------------------------------------------------------------
  void cycle(const rt::CycleInfo& info) {
    if (!info.catch_up) consecutive_late = info.late ? consecutive_late + 1 : 0;
    const auto overrun_limit = static_cast<std::uint32_t>(config.rt.max_consecutive_late_cycles);
    const service::FaultSet loop_faults = overrun_limit > 0 && consecutive_late >= overrun_limit
                                              ? service::bit(service::Fault::kRtOverrun)
                                              : 0;
    const auto decimation = static_cast<std::uint64_t>(config.rt.telemetry_decimation);
    const bool telemetry = info.cycle % decimation == 0;
    bool pushed = false;
    for (std::size_t i = 0; i < actuators.size(); ++i) {
      TelemetrySample sample;
      actuators[i]->step(info, loop_faults, telemetry ? &sample : nullptr);
      if (telemetry) {
        sample.actuator_index = static_cast<std::uint32_t>(i);
        if (ring->try_push(sample)) {
          pushed = true;
        } else {
          telemetry_drops.fetch_add(1, std::memory_order_relaxed);
        }
      }
    }
    if (pushed) wakeup.notify();
  }

  // ---- telemetry publisher (non-RT) ---------------------------------------------------------
  void publish_telemetry() {
    TelemetrySample s;
    while (ring->try_pop(s)) {
      const isa_v2_Telemetry message = to_message(s, actuators[s.actuator_index]->config().id);
      // Best effort: a failed write is a lost sample.
      dds->v2.telemetry.write(message);
      if (dds->v1) dds->v1->telemetry.write(idl::to_v1(message));
    }
  }

  void telemetry_thread() {
    while (!stop_telemetry.load(std::memory_order_acquire)) {
      wakeup.wait(std::chrono::milliseconds(100));
      publish_telemetry();
    }
    publish_telemetry();
  }

  // ---- command side (non-RT) ----------------------------------------------------------------
  ActuatorSupervisor* find(std::uint32_t id) {
    for (ActuatorSupervisor& s : supervisors)
      if (s.id() == id) return &s;
    return nullptr;
  }

  std::string unknown_actuator(std::uint32_t id) const {
    std::string ids;
    for (const auto& a : actuators)
      ids += (ids.empty() ? "" : ", ") + std::to_string(a->config().id);
    return "actuator_id = " + std::to_string(id) + " is not hosted here (hosted: " + ids + ")";
  }

  // State commands, tuning: the reply for an unknown actuator, else the supervisor's.
  template <class Result, class Request, class Handler>
  Result reply(const Request& request, Handler&& handler) {
    if (ActuatorSupervisor* s = find(request.actuator_id)) return handler(*s);
    Result r{};
    r.actuator_id = request.actuator_id;
    r.client_id = request.client_id;
    r.request_id = request.request_id;
    r.code = isa_v2_RESULT_REJECTED_UNKNOWN_ACTUATOR;
    idl::copy_text(r.reason, unknown_actuator(request.actuator_id));
    return r;
  }

  template <class Result>
  void log_result(const char* what, const Result& r) {
    if (r.code == isa_v2_RESULT_ACCEPTED) {
      spdlog::info("{} from client {} request {} for actuator {}: accepted ({})", what, r.client_id,
                   r.request_id, r.actuator_id, r.reason);
    } else {
      command_warning("{} from client {} request {} for actuator {} rejected (code {}): {}", what,
                      r.client_id, r.request_id, r.actuator_id, static_cast<int>(r.code), r.reason);
    }
  }

  // Writes a v2 answer (status, ownership, result) to the writer of each version it goes to.
  template <class V2Answer, class Select>
  void publish(const V2Answer& answer, Select&& writer_of, const char* what) {
    write_or_warn(writer_of(dds->v2), answer, what);
    if (dds->v1) {
      auto& writer = writer_of(*dds->v1);
      write_or_warn(writer, as_version<typename std::decay_t<decltype(writer)>::Sample>(answer),
                    what);
    }
  }

  template <class V>
  void handle_state_commands(Endpoints<V>& e) {
    drain(e.state_commands, [&](const auto& sample, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      const isa_v2_StateCommand cmd = as_v2<V>(sample);
      const auto r = reply<isa_v2_StateCommandResult>(
          cmd, [&](ActuatorSupervisor& s) { return s.on_state_command(cmd); });
      log_result("state command", r);
      write_or_warn(e.state_result, as_version<typename V::StateCommandResult>(r),
                    "state command result");
    });
  }

  // The SMC gain inversion in force: a v1 tuning request cannot name it, so it stays.
  isa_v2_GainInversion active_inversion(std::uint32_t actuator_id) {
    isa_v2_Status status{};
    if (ActuatorSupervisor* s = find(actuator_id)) s->fill_status(status);
    return status.smc.inversion;
  }

  template <class V>
  void handle_tuning(Endpoints<V>& e) {
    drain(e.tuning_requests, [&](const auto& sample, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      isa_v2_TuningRequest request;
      if constexpr (std::is_same_v<V, V2>) {
        request = sample;
      } else {
        request = idl::to_v2(sample, active_inversion(sample.actuator_id));
      }
      const auto r = reply<isa_v2_TuningResult>(
          request, [&](ActuatorSupervisor& s) { return s.on_tuning(request); });
      log_result("tuning request", r);
      write_or_warn(e.tuning_result, as_version<typename V::TuningResult>(r), "tuning result");
    });
  }

  template <class V>
  void handle_motion_commands(Endpoints<V>& e) {
    drain(e.motion_commands, [&](const auto& sample, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      const isa_v2_MotionCommand command = as_v2<V>(sample);
      MotionReply reply;
      if (ActuatorSupervisor* s = find(command.actuator_id)) {
        reply = s->on_motion(command);
      } else {
        reply.message.actuator_id = command.actuator_id;
        reply.message.client_id = command.client_id;
        reply.message.request_id = command.request_id;
        reply.message.code = isa_v2_RESULT_REJECTED_UNKNOWN_ACTUATOR;
        idl::copy_text(reply.message.reason, unknown_actuator(command.actuator_id));
      }
      log_result("motion command", reply.message);
      write_or_warn(e.motion_result, as_version<typename V::MotionResult>(reply.bind()),
                    "motion result");
    });
  }

  // A motion's end goes to both versions: the result topics are keyed by actuator only, and
  // the client that started it reads the version it wrote.
  void publish_motion_results() {
    for (ActuatorSupervisor& s : supervisors) {
      for (MotionReply& reply : s.take_motion_results()) {
        spdlog::info("motion request {} of client {} on actuator {}: {} ({}, {} sweep points)",
                     reply.message.request_id, reply.message.client_id, reply.message.actuator_id,
                     reply.message.code == isa_v2_RESULT_COMPLETED ? "completed" : "aborted",
                     reply.message.reason, reply.sweep.size());
        publish(
            reply.bind(), [](auto& e) -> auto& { return e.motion_result; }, "motion result");
      }
    }
  }

  void publish_ownership(const isa_v2_OwnershipStatus& status) {
    publish(
        status, [](auto& e) -> auto& { return e.ownership_status; }, "ownership status");
  }

  template <class V>
  void handle_ownership(Endpoints<V>& e) {
    drain(e.ownership_requests, [&](const auto& sample, const dds_sample_info_t& info) {
      if (info.instance_state != DDS_IST_ALIVE) {
        for (ActuatorSupervisor& s : supervisors) {
          if (auto status = s.on_instance_lost(info.instance_handle)) publish_ownership(*status);
        }
        return;
      }
      if (!info.valid_data) return;
      const isa_v2_OwnershipRequest request = as_v2<V>(sample);
      ActuatorSupervisor* s = find(request.actuator_id);
      if (s == nullptr) {
        ownership_warning("ownership request from client {}: {}", request.client_id,
                          unknown_actuator(request.actuator_id));
        return;
      }
      publish_ownership(s->on_ownership(request, info.instance_handle));
    });
  }

  template <class V>
  void handle_setpoints(Endpoints<V>& e) {
    drain(e.setpoints, [&](const auto& sample, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      const isa_v2_Setpoint sp = as_v2<V>(sample);
      ActuatorSupervisor* s = find(sp.actuator_id);
      const std::optional<std::string> rejected =
          s != nullptr ? s->on_setpoint(sp) : unknown_actuator(sp.actuator_id);
      if (rejected) {
        setpoint_warning("setpoint {} from client {} for actuator {} rejected: {}",
                         sp.sequence_number, sp.client_id, sp.actuator_id, *rejected);
      }
    });
  }

  // Answers once per addressed actuator hosted here; an id not hosted gets no answer (another
  // service hosts it, or nobody: then the sender hears nothing, which its tool reports).
  void handle_all_stops() {
    drain(dds->all_stop.requests, [&](const isa_v2_AllStop& stop, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      for (ActuatorSupervisor& s : supervisors) {
        if (stop.actuator_id != isa_v2_ALL_ACTUATORS && stop.actuator_id != s.id()) continue;
        const isa_v2_AllStopResult r = s.on_all_stop(stop);
        spdlog::warn("all-stop request {} from client {} for actuator {}: {}", r.request_id,
                     r.client_id, r.actuator_id, r.reason);
        write_or_warn(dds->all_stop.results, r, "all-stop result");
      }
    });
  }

  // ---- id conflicts (conflict_monitor.hpp) ------------------------------------------------
  template <class Status>
  void watch_other_status(idl::Reader<Status>& reader, int version) {
    drain(reader, [&](const Status& status, const dds_sample_info_t& info) {
      if (info.instance_state != DDS_IST_ALIVE) {
        conflicts.gone(status.actuator_id, info.publication_handle, version);
        return;
      }
      if (!info.valid_data) return;
      constexpr bool v2 = std::is_same_v<Status, isa_v2_Status>;
      if constexpr (v2) {
        if (status.service_instance_id == identity.instance_id) return;  // ours after all
      } else {
        // A service publishing v2 as well is named by its v2 Status (host, pid): its v1 one,
        // which may arrive first, is left to that.
        const std::optional<dds_guid_t> p =
            participant_of(reader.handle(), info.publication_handle);
        if (p && has_writer_on(dds->other_status_v2.reader.handle(), *p)) return;
      }
      conflicts.seen({status.actuator_id, info.publication_handle, version, describe_other(status),
                      v2, rt::monotonic_now_ns()});
    });
  }

  void check_conflicts() {
    watch_other_status(dds->other_status_v2.reader, 2);
    watch_other_status(dds->other_status_v1.reader, 1);
    conflicts.expire(rt::monotonic_now_ns());
    for (ActuatorSupervisor& s : supervisors) s.set_conflict(conflicts.conflict(s.id()));
  }

  template <class V>
  void handle_requests(Endpoints<V>& e) {
    handle_ownership(e);
    handle_state_commands(e);
    handle_tuning(e);
    handle_motion_commands(e);
    handle_setpoints(e);
  }

  // ---- status (non-RT) ----------------------------------------------------------------------
  void fill_loop(isa_v2_LoopStatistics& out) {
    const rt::LoopStats now = loop->stats();
    const rt::LatencyHistogram latency = now.latency.since(window_start.latency);
    const rt::LatencyHistogram execution = now.execution.since(window_start.execution);
    out.period_ns = loop->config().period_ns;
    out.cycles = now.calls;
    out.wakeup_latency_p50_ns = latency.percentile(0.5);
    out.wakeup_latency_p99_ns = latency.percentile(0.99);
    out.wakeup_latency_max_ns = latency.max_ns();
    out.execution_time_p50_ns = execution.percentile(0.5);
    out.execution_time_p99_ns = execution.percentile(0.99);
    out.execution_time_max_ns = execution.max_ns();
    out.late_cycles = now.late_wakeups;
    out.telemetry_drops = telemetry_drops.load(std::memory_order_relaxed);
    out.wakeup_latency_max_all_time_ns = now.latency.max_ns();
    out.execution_time_max_all_time_ns = now.execution.max_ns();
    out.stalls = now.stalls;
    out.longest_stall_ns = now.longest_stall_ns;
  }

  void publish_status(ActuatorSupervisor& s) {
    isa_v2_Status status{};
    s.fill_status(status);
    fill_loop(status.loop);
    idl::copy_text(status.service_host, identity.host);
    status.service_pid = identity.pid;
    status.service_instance_id = identity.instance_id;
    publish(
        status, [](auto& e) -> auto& { return e.status; }, "status");
  }

  void publish_changed_status() {
    for (ActuatorSupervisor& s : supervisors) {
      if (s.take_status_changed()) publish_status(s);
    }
  }

  void poll_supervisors() {
    for (ActuatorSupervisor& s : supervisors) s.poll();
    publish_motion_results();
    publish_changed_status();
  }

  void periodic_status() {
    window_start = window_next;
    window_next = loop->stats();
    for (ActuatorSupervisor& s : supervisors) {
      s.take_status_changed();
      publish_status(s);
    }
  }

  // ---- start and stop -----------------------------------------------------------------------
  void start_loop() {
    loop = std::make_unique<rt::PeriodicLoop>(loop_config(config.rt),
                                              [this](const rt::CycleInfo& info) { cycle(info); });
    const rt::PeriodicLoop::StartStatus started = loop->start();
    if ((config.rt.priority > 0 && !started.fifo) ||
        (config.rt.lock_memory && !started.memory_locked) ||
        (config.rt.cpu >= 0 && !started.pinned)) {
      spdlog::warn("RT loop: {}", started.message);
    } else {
      spdlog::info("RT loop: {}", started.message);
    }
    window_start = window_next = loop->stats();
  }

  // Decelerate what moves, hold, then disable (SIGTERM/SIGINT).
  void stop_motion() {
    spdlog::info("stopping: decelerating, then DISABLED");
    for (ActuatorSupervisor& s : supervisors) {
      if (s.state() == service::State::kActive) s.handle(service::Event::kHold);
    }
    publish_changed_status();
    const std::int64_t deadline = rt::monotonic_now_ns() + kShutdownStop_ns;
    auto stopping = [&] {
      return std::any_of(supervisors.begin(), supervisors.end(), [](const ActuatorSupervisor& s) {
        return s.state() == service::State::kStopping;
      });
    };
    while (stopping() && rt::monotonic_now_ns() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      poll_supervisors();
    }
    for (ActuatorSupervisor& s : supervisors) {
      if (service::loop_closed(s.state())) s.handle(service::Event::kDisable);
    }
    publish_changed_status();
    // Let the RT side run the DISABLED state for a few cycles before it stops.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  int run() {
    for (const service::ActuatorConfig& a : config.actuators)
      actuators.push_back(std::make_unique<Actuator>(a, config.rt));
    for (auto& a : actuators) supervisors.emplace_back(*a);
    dds.emplace(static_cast<dds_domainid_t>(config.dds.domain_id), config.dds.publish_v1);
    guard_handle.store(dds->guard.handle());
    spdlog::info("DDS participant on domain {}: isa/v2 topics{}", config.dds.domain_id,
                 config.dds.publish_v1 ? " and isa/v1 beside them" : " only");

    std::vector<std::string> backend_errors;
    for (auto& a : actuators) backend_errors.push_back(a->start_backend());
    std::thread publisher([this] { telemetry_thread(); });
    start_loop();
    for (std::size_t i = 0; i < supervisors.size(); ++i)
      supervisors[i].backend_started(backend_errors[i]);
    for (ActuatorSupervisor& s : supervisors) publish_ownership(s.ownership_status());
    publish_changed_status();
    spdlog::info("isa-service running: {} actuator(s), {} Hz", actuators.size(),
                 std::lround(1.0 / config.rt.period_s));

    idl::WaitSet waitset(dds->participant);
    std::vector<dds_entity_t> conditions;
    const std::vector<dds_entity_t> readers = dds->readers();
    for (dds_entity_t reader : readers) {
      conditions.push_back(
          idl::check(dds_create_readcondition(reader, DDS_ANY_STATE), "readcondition"));
      waitset.attach(conditions.back(), static_cast<dds_attach_t>(conditions.size()));
    }
    waitset.attach(dds->guard.handle(), 0);
    QosMismatchMonitor qos_monitor(dds->participant.handle(), readers,
                                   [](const std::string& line) { spdlog::warn("{}", line); });
    std::int64_t next_status_ns = rt::monotonic_now_ns() + kStatusPeriod_ns;
    while (!stop.load(std::memory_order_acquire)) {
      waitset.wait(options.command_poll_ns);
      handle_all_stops();  // first: an emergency stop waits for nothing
      check_conflicts();
      handle_requests(dds->v2);
      if (dds->v1) handle_requests(*dds->v1);
      poll_supervisors();
      if (rt::monotonic_now_ns() >= next_status_ns) {
        periodic_status();
        qos_monitor.poll(rt::monotonic_now_ns());
        next_status_ns += kStatusPeriod_ns;
        if (next_status_ns < rt::monotonic_now_ns())
          next_status_ns = rt::monotonic_now_ns() + kStatusPeriod_ns;
      }
    }

    stop_motion();
    loop->stop();
    for (auto& a : actuators) a->stop_backend();
    const rt::LoopStats stats = loop->stats();
    spdlog::info(
        "RT loop stopped: {} calls, {} late wake-ups, max latency {} us, {} telemetry drops",
        stats.calls, stats.late_wakeups, stats.max_latency_ns / 1000, telemetry_drops.load());
    stop_telemetry.store(true, std::memory_order_release);
    wakeup.notify();
    publisher.join();
    for (ActuatorSupervisor& s : supervisors) publish_status(s);
    // Give reliable samples a moment to reach matched readers before the participant goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    guard_handle.store(0);
    for (dds_entity_t c : conditions) dds_delete(c);
    return 0;
  }
};

Service::Service(service::ServiceConfig config, ServiceOptions options)
    : impl_(std::make_unique<Impl>(std::move(config), options)) {}
Service::~Service() {
  if (impl_ && impl_->loop) impl_->loop->stop();
}

int Service::run() {
  return impl_->run();
}

void Service::request_stop() {
  impl_->stop.store(true, std::memory_order_release);
  const dds_entity_t guard = impl_->guard_handle.load();
  if (guard > 0) dds_set_guardcondition(guard, true);
}

}  // namespace isa::daemon
