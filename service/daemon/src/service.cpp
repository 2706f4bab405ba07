#include "service.hpp"

#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string_view>
#include <thread>

#include "actuator.hpp"
#include "isa/idl/dds.hpp"
#include "isa/rt/periodic_loop.hpp"
#include "isa/rt/spsc_ring.hpp"
#include "isa/rt/wakeup.hpp"
#include "isa/service/state_machine.hpp"

namespace isa::daemon {

namespace {

constexpr std::size_t kTelemetryRingSize = 4096;
using TelemetryRing = rt::SpscRing<TelemetrySample, kTelemetryRingSize>;
constexpr dds_duration_t kCommandPoll_ns = DDS_MSECS(50);
constexpr std::int64_t kStatusPeriod_ns = 500'000'000;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

template <std::size_t N>
void copy_text(char (&out)[N], std::string_view text) {
  const std::size_t n = std::min(text.size(), N - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

isa_v1_ActuatorState to_idl(service::State state) {
  return static_cast<isa_v1_ActuatorState>(state);
}

rt::LatePolicy to_rt(service::LatePolicy policy) {
  return policy == service::LatePolicy::kSkip ? rt::LatePolicy::kSkip : rt::LatePolicy::kCatchUp;
}

rt::LoopConfig loop_config(const service::RtOptions& rt) {
  rt::LoopConfig config;
  config.period_ns = std::llround(rt.period_s * 1e9);
  config.late_policy = to_rt(rt.late_policy);
  // catch_up promises exact plant time: run up to 20 ms of missed periods back to back (a
  // stall on a loaded, non-RT machine), so the controller is not held open-loop for them.
  config.max_catch_up_cycles =
      static_cast<std::uint32_t>(std::clamp(std::llround(0.02 / rt.period_s), 3LL, 1000LL));
  config.use_fifo = rt.priority > 0;
  config.fifo_priority = rt.priority > 0 ? rt.priority : 1;
  config.lock_memory = rt.lock_memory;
  return config;
}

// Per actuator, owned by the non-RT side.
struct Supervisor {
  service::StateMachine machine;
  std::uint64_t epoch = 0;
  std::int64_t transition_time_ns = 0;
  service::Reason transition_reason = service::Reason::kNotApplicable;
  service::State previous_state = service::State::kInit;
  std::uint64_t setpoint_client = 0;
  std::uint64_t setpoint_sequence = 0;
  bool has_setpoint_sequence = false;
};

}  // namespace

std::vector<std::string> check_consistency(const service::ServiceConfig& config) {
  std::vector<std::string> problems;
  for (const service::ActuatorConfig& a : config.actuators) {
    const double plant_period = a.plant.integration.control_period_s;
    if (std::abs(plant_period - config.rt.period_s) > 1e-12 * std::max(1.0, plant_period)) {
      problems.push_back("actuators[" + a.name + "]: the plant parameter file's control period " +
                         std::to_string(plant_period) + " s differs from rt.period_s = " +
                         std::to_string(config.rt.period_s) + " s");
    }
    if (a.backend != service::BackendKind::kSimulated) {
      problems.push_back("actuators[" + a.name +
                         "].backend = hardware is not supported yet (only simulated)");
    }
  }
  return problems;
}

struct Service::Impl {
  explicit Impl(service::ServiceConfig c) : config(std::move(c)) {}

  service::ServiceConfig config;
  std::vector<std::unique_ptr<Actuator>> actuators;
  std::vector<Supervisor> supervisors;
  std::unique_ptr<TelemetryRing> ring = std::make_unique<TelemetryRing>();
  rt::Wakeup wakeup;
  std::atomic<std::uint64_t> telemetry_drops{0};
  std::atomic<bool> stop{false};
  std::atomic<bool> stop_telemetry{false};
  std::atomic<dds_entity_t> guard_handle{0};
  std::unique_ptr<rt::PeriodicLoop> loop;

  std::optional<idl::Participant> participant;
  std::optional<idl::Topic<isa_v1_Telemetry>> telemetry_topic;
  std::optional<idl::Topic<isa_v1_Status>> status_topic;
  std::optional<idl::Topic<isa_v1_StateCommand>> command_topic;
  std::optional<idl::Topic<isa_v1_StateCommandResult>> result_topic;
  std::optional<idl::Topic<isa_v1_Setpoint>> setpoint_topic;
  std::optional<idl::Writer<isa_v1_Telemetry>> telemetry_writer;
  std::optional<idl::Writer<isa_v1_Status>> status_writer;
  std::optional<idl::Writer<isa_v1_StateCommandResult>> result_writer;
  std::unique_ptr<idl::Reader<isa_v1_StateCommand>> command_reader;
  std::unique_ptr<idl::Reader<isa_v1_Setpoint>> setpoint_reader;
  std::optional<idl::GuardCondition> guard;
  // Network input can arrive at any rate: each kind of rejection is logged at most once a
  // second (state commands, setpoints).
  struct WarningLimit {
    std::int64_t last_ns = -2'000'000'000;
    std::uint64_t suppressed = 0;
  };
  WarningLimit command_warnings;
  WarningLimit setpoint_warnings;

  // ---- RT side ----------------------------------------------------------------------------
  void cycle(const rt::CycleInfo& info) {
    const auto decimation = static_cast<std::uint64_t>(config.rt.telemetry_decimation);
    const bool telemetry = info.cycle % decimation == 0;
    bool pushed = false;
    for (std::size_t i = 0; i < actuators.size(); ++i) {
      TelemetrySample sample;
      actuators[i]->step(info, telemetry ? &sample : nullptr);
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
      const Actuator& actuator = *actuators[s.actuator_index];
      isa_v1_Telemetry t{};
      t.actuator_id = actuator.config().id;
      t.sequence_number = s.sequence_number;
      t.sample_time_ns = s.sample_time_ns;
      t.plant_time_s = s.frame.time_s;
      t.piston_position_m = s.frame.piston_position_m;
      t.position_sample_count = s.frame.position_sample_count;
      t.spool_position_m = s.frame.spool_position_m;
      t.force_N = s.frame.force_N;
      t.supply_pressure_Pa = s.frame.supply_pressure_Pa;
      t.return_pressure_Pa = s.frame.return_pressure_Pa;
      t.chamber_pressure_1_Pa = s.frame.chamber_pressure_1_Pa;
      t.chamber_pressure_2_Pa = s.frame.chamber_pressure_2_Pa;
      t.motor_current_A = s.frame.motor_current_A;
      t.sensor_saturation = s.frame.saturated;
      t.estimated_position_m = s.estimate.position_m;
      t.estimated_velocity_m_s = s.estimate.velocity_m_s;
      t.estimated_acceleration_m_s2 = s.estimate.acceleration_m_s2;
      t.estimated_mass_ratio = s.mass_ratio;
      t.demand_position_m = s.demand.position_m;
      t.demand_velocity_m_s = s.demand.velocity_m_s;
      t.demand_acceleration_m_s2 = s.demand.acceleration_m_s2;
      t.demand_jerk_m_s3 = s.demand.jerk_m_s3;
      t.controller_kind = isa_v1_CONTROLLER_SLIDING_MODE;
      t.spool_command_m = s.spool_command_m;
      t.transfer_offset_m = 0.0;
      t.surface_m_s2 = s.smc.surface_m_s2;
      t.boundary_layer_m_s2 = s.smc.boundary_layer_m_s2;
      t.switching_gain_m_s3 = s.smc.switching_gain_m_s3;
      t.equivalent_control_m_s3 = s.smc.equivalent_control_m_s3;
      t.inversion_region = static_cast<std::uint8_t>(s.smc.inversion_region);
      t.state = to_idl(s.state);
      t.active_faults = 0;
      t.limit_flags = s.limit_flags;
      telemetry_writer->write(t);
    }
  }

  void telemetry_thread() {
    while (!stop_telemetry.load(std::memory_order_acquire)) {
      wakeup.wait(std::chrono::milliseconds(100));
      publish_telemetry();
    }
    publish_telemetry();
  }

  // ---- command / status side (non-RT) -------------------------------------------------------
  std::optional<std::size_t> find_actuator(std::uint32_t id) const {
    for (std::size_t i = 0; i < actuators.size(); ++i) {
      if (actuators[i]->config().id == id) return i;
    }
    return std::nullopt;
  }

  std::string hosted_ids() const {
    std::string ids;
    for (const auto& a : actuators)
      ids += (ids.empty() ? "" : ", ") + std::to_string(a->config().id);
    return ids;
  }

  template <class... Args>
  static void warn_limited(WarningLimit& limit, spdlog::format_string_t<Args...> format,
                           Args&&... args) {
    const std::int64_t now = monotonic_ns();
    if (now - limit.last_ns < 1'000'000'000) {
      ++limit.suppressed;
      return;
    }
    if (limit.suppressed > 0) spdlog::warn("({} similar warnings suppressed)", limit.suppressed);
    limit.suppressed = 0;
    limit.last_ns = now;
    spdlog::warn(format, std::forward<Args>(args)...);
  }

  void apply(std::size_t index, const service::Transition& t) {
    Supervisor& sup = supervisors[index];
    if (!t.changed()) return;
    ++sup.epoch;
    sup.previous_state = t.from;
    sup.transition_time_ns = monotonic_ns();
    sup.transition_reason = t.reason;
    const service::Supervision& s = actuators[index]->config().supervision;
    const double decel = t.event == service::Event::kQuickStop ? s.quick_stop_deceleration_m_s2
                                                               : s.stop_deceleration_m_s2;
    actuators[index]->mode_in.write(ModeCommand{t.to, sup.epoch, decel});
    spdlog::info("actuator {} ({}): {} -> {} ({})", actuators[index]->config().id,
                 actuators[index]->config().name, service::to_string(t.from),
                 service::to_string(t.to), service::to_string(t.reason));
    publish_status(index);
  }

  void publish_status(std::size_t index) {
    const Actuator& actuator = *actuators[index];
    const Supervisor& sup = supervisors[index];
    const service::ActuatorConfig& c = actuator.config();
    isa_v1_Status st{};
    st.actuator_id = c.id;
    copy_text(st.actuator_name, c.name);
    st.time_ns = monotonic_ns();
    st.state = to_idl(sup.machine.state());
    st.previous_state = to_idl(sup.previous_state);
    st.transition_time_ns = sup.transition_time_ns;
    copy_text(st.transition_reason, service::to_string(sup.transition_reason));
    st.active_faults = sup.machine.active_faults();
    st.latched_faults = sup.machine.latched_faults();
    st.owner_client_id = 0;
    copy_text(st.owner_name, "");
    st.controller_kind = isa_v1_CONTROLLER_SLIDING_MODE;
    st.demand_source = static_cast<isa_v1_DemandSource>(c.tuning.demand_source);
    st.smc.lambda_rad_s = c.tuning.smc.lambda_rad_s;
    st.smc.eta_m_s3 = c.tuning.smc.eta_m_s3;
    st.smc.gain_bound = c.tuning.smc.gain_bound;
    st.smc.g_factor = c.tuning.smc.g_factor;
    st.linear.damping_ratio = c.tuning.linear.damping_ratio;
    st.linear.phase_margin_rad = c.tuning.linear.phase_margin_rad;
    st.linear.dual_gain_compensation = c.tuning.linear.dual_gain_compensation;
    st.backend = static_cast<isa_v1_BackendKind>(c.backend);
    if (loop) {
      const rt::LoopStats stats = loop->stats();
      st.loop.period_ns = loop->config().period_ns;
      st.loop.cycles = stats.calls;
      st.loop.wakeup_latency_p50_ns = stats.latency.percentile(0.5);
      st.loop.wakeup_latency_p99_ns = stats.latency.percentile(0.99);
      st.loop.wakeup_latency_max_ns = stats.max_latency_ns;
      st.loop.execution_time_max_ns = stats.max_execution_ns;
      st.loop.late_cycles = stats.late_wakeups;
    }
    st.loop.telemetry_drops = telemetry_drops.load(std::memory_order_relaxed);
    copy_text(st.service_version, ISA_VERSION);
    copy_text(st.git_revision, ISA_GIT_REVISION);
    copy_text(st.plant_parameter_file, c.plant_parameter_file);
    const dds_return_t rc = status_writer->write(st);
    if (rc < 0) spdlog::warn("status write failed: {}", idl::error_text(rc));
  }

  void handle_state_commands() {
    while (command_reader->take() > 0) {
      command_reader->for_each_valid([&](const isa_v1_StateCommand& cmd, const dds_sample_info_t&) {
        isa_v1_StateCommandResult r{};
        r.actuator_id = cmd.actuator_id;
        r.client_id = cmd.client_id;
        r.request_id = cmd.request_id;
        char reason[160];
        const std::optional<std::size_t> index = find_actuator(cmd.actuator_id);
        if (!index) {
          r.code = isa_v1_RESULT_REJECTED_UNKNOWN_ACTUATOR;
          r.state_before = r.state_after = isa_v1_STATE_INIT;
          std::snprintf(reason, sizeof reason, "actuator_id = %u is not hosted here (hosted: %s)",
                        cmd.actuator_id, hosted_ids().c_str());
        } else if (static_cast<unsigned>(cmd.command) >= service::kCommandCount) {
          const service::State s = supervisors[*index].machine.state();
          r.code = isa_v1_RESULT_REJECTED_INVALID;
          r.state_before = r.state_after = to_idl(s);
          std::snprintf(reason, sizeof reason, "command = %u is not a StateCommandKind [0, %zu]",
                        static_cast<unsigned>(cmd.command), service::kCommandCount - 1);
        } else {
          const service::Transition t =
              supervisors[*index].machine.command(static_cast<service::Command>(cmd.command));
          r.code = t.rejected() ? isa_v1_RESULT_REJECTED_STATE : isa_v1_RESULT_ACCEPTED;
          r.state_before = to_idl(t.from);
          r.state_after = to_idl(t.rejected() ? t.from : t.to);
          std::snprintf(reason, sizeof reason, "%.*s",
                        static_cast<int>(service::to_string(t.reason).size()),
                        service::to_string(t.reason).data());
          apply(*index, t);
        }
        copy_text(r.reason, reason);
        if (r.code == isa_v1_RESULT_ACCEPTED) {
          spdlog::info("state command {} from client {} request {}: accepted ({})",
                       static_cast<unsigned>(cmd.command), cmd.client_id, cmd.request_id, reason);
        } else {
          warn_limited(command_warnings,
                       "state command {} for actuator {} from client {} request {} rejected: {}",
                       static_cast<unsigned>(cmd.command), cmd.actuator_id, cmd.client_id,
                       cmd.request_id, reason);
        }
        const dds_return_t rc = result_writer->write(r);
        if (rc < 0) spdlog::warn("state command result write failed: {}", idl::error_text(rc));
      });
      if (command_reader->count() < command_reader->capacity()) break;
    }
  }

  void handle_setpoints() {
    while (setpoint_reader->take() > 0) {
      setpoint_reader->for_each_valid([&](const isa_v1_Setpoint& sp, const dds_sample_info_t&) {
        const std::optional<std::size_t> index = find_actuator(sp.actuator_id);
        if (!index) {
          warn_limited(setpoint_warnings,
                       "setpoint rejected: actuator_id = {} is not hosted here (hosted: {})",
                       sp.actuator_id, hosted_ids());
          return;
        }
        const service::SoftLimits& limits = actuators[*index]->config().soft_limits;
        if (!std::isfinite(sp.position_m) || sp.position_m < limits.min_position_m ||
            sp.position_m > limits.max_position_m) {
          warn_limited(setpoint_warnings,
                       "setpoint rejected: actuator {} position_m = {} is outside [{}, {}]",
                       sp.actuator_id, sp.position_m, limits.min_position_m, limits.max_position_m);
          return;
        }
        if (sp.has_feed_forward &&
            (!std::isfinite(sp.velocity_m_s) || !std::isfinite(sp.acceleration_m_s2))) {
          warn_limited(setpoint_warnings,
                       "setpoint rejected: actuator {} feed-forward is not finite", sp.actuator_id);
          return;
        }
        Supervisor& sup = supervisors[*index];
        if (sup.has_setpoint_sequence && sp.client_id == sup.setpoint_client &&
            sp.sequence_number <= sup.setpoint_sequence) {
          return;  // older or equal: dropped (isa.idl)
        }
        if (!service::tracking(sup.machine.state())) {
          warn_limited(setpoint_warnings,
                       "setpoint ignored: actuator {} is {}, setpoints are followed in ACTIVE",
                       sp.actuator_id, service::to_string(sup.machine.state()));
          return;
        }
        sup.has_setpoint_sequence = true;
        sup.setpoint_client = sp.client_id;
        sup.setpoint_sequence = sp.sequence_number;
        actuators[*index]->setpoint_in.write(SetpointCommand{sp.position_m, sup.epoch, true});
      });
      if (setpoint_reader->count() < setpoint_reader->capacity()) break;
    }
  }

  void finish_stops() {
    for (std::size_t i = 0; i < actuators.size(); ++i) {
      Supervisor& sup = supervisors[i];
      if (sup.machine.state() != service::State::kStopping) continue;
      const RtFeedback& fb = actuators[i]->feedback_out.read();
      if (fb.epoch == sup.epoch && fb.at_rest)
        apply(i, sup.machine.handle(service::Event::kStopComplete));
    }
  }

  void start_dds() {
    participant.emplace(static_cast<dds_domainid_t>(config.dds.domain_id));
    telemetry_topic.emplace(*participant);
    status_topic.emplace(*participant);
    command_topic.emplace(*participant);
    result_topic.emplace(*participant);
    setpoint_topic.emplace(*participant);
    telemetry_writer.emplace(*participant, *telemetry_topic);
    status_writer.emplace(*participant, *status_topic);
    result_writer.emplace(*participant, *result_topic);
    command_reader =
        std::make_unique<idl::Reader<isa_v1_StateCommand>>(*participant, *command_topic, 16);
    setpoint_reader =
        std::make_unique<idl::Reader<isa_v1_Setpoint>>(*participant, *setpoint_topic, 64);
    guard.emplace(*participant);
    guard_handle.store(guard->handle());
  }

  int run() {
    for (const service::ActuatorConfig& a : config.actuators) {
      actuators.push_back(std::make_unique<Actuator>(a, config.rt));
      supervisors.emplace_back();
    }
    start_dds();
    spdlog::info("DDS participant on domain {}", config.dds.domain_id);
    if (config.rt.cpu >= 0)
      spdlog::warn("rt.cpu = {}: CPU pinning is not implemented yet", config.rt.cpu);

    loop = std::make_unique<rt::PeriodicLoop>(loop_config(config.rt),
                                              [this](const rt::CycleInfo& info) { cycle(info); });
    std::thread publisher([this] { telemetry_thread(); });
    const rt::PeriodicLoop::StartStatus started = loop->start();
    if ((config.rt.priority > 0 && !started.fifo) ||
        (config.rt.lock_memory && !started.memory_locked)) {
      spdlog::warn("RT loop: {}", started.message);
    } else {
      spdlog::info("RT loop: {}", started.message);
    }
    for (std::size_t i = 0; i < actuators.size(); ++i) {
      apply(i, supervisors[i].machine.handle(service::Event::kInitComplete));
    }
    spdlog::info("isa-service running: {} actuator(s), {} Hz", actuators.size(),
                 std::lround(1.0 / config.rt.period_s));

    idl::WaitSet waitset(*participant);
    const dds_entity_t command_condition = idl::check(
        dds_create_readcondition(command_reader->handle(), DDS_ANY_STATE), "readcondition");
    const dds_entity_t setpoint_condition = idl::check(
        dds_create_readcondition(setpoint_reader->handle(), DDS_ANY_STATE), "readcondition");
    waitset.attach(command_condition, 1);
    waitset.attach(setpoint_condition, 2);
    waitset.attach(guard->handle(), 3);
    std::int64_t next_status_ns = monotonic_ns() + kStatusPeriod_ns;
    while (!stop.load(std::memory_order_acquire)) {
      waitset.wait(kCommandPoll_ns);
      handle_state_commands();
      handle_setpoints();
      finish_stops();
      if (monotonic_ns() >= next_status_ns) {
        for (std::size_t i = 0; i < actuators.size(); ++i) publish_status(i);
        next_status_ns += kStatusPeriod_ns;
        if (next_status_ns < monotonic_ns()) next_status_ns = monotonic_ns() + kStatusPeriod_ns;
      }
    }

    spdlog::info("stopping: valve to null, DISABLED");
    for (std::size_t i = 0; i < actuators.size(); ++i) {
      if (service::loop_closed(supervisors[i].machine.state())) {
        apply(i, supervisors[i].machine.command(service::Command::kDisable));
      }
    }
    // Let the RT side run the DISABLED state for a few cycles, then stop it.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    loop->stop();
    for (auto& a : actuators) a->apply_valve_null();
    const rt::LoopStats stats = loop->stats();
    spdlog::info(
        "RT loop stopped: {} calls, {} late wake-ups, max latency {} us, {} telemetry drops",
        stats.calls, stats.late_wakeups, stats.max_latency_ns / 1000, telemetry_drops.load());
    stop_telemetry.store(true, std::memory_order_release);
    wakeup.notify();
    publisher.join();
    for (std::size_t i = 0; i < actuators.size(); ++i) publish_status(i);
    // Give reliable samples a moment to reach matched readers before the participant goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    guard_handle.store(0);
    dds_delete(setpoint_condition);
    dds_delete(command_condition);
    return 0;
  }
};

Service::Service(service::ServiceConfig config)
    : impl_(std::make_unique<Impl>(std::move(config))) {}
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
