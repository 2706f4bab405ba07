#include "isa/plant/fault_injecting_backend.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

namespace isa::plant {

double& channel_value(SensorFrame& sensors, SensorChannel channel) {
  switch (channel) {
    case SensorChannel::kPosition:
      return sensors.piston_position_m;
    case SensorChannel::kSpool:
      return sensors.spool_position_m;
    case SensorChannel::kForce:
      return sensors.force_N;
    case SensorChannel::kSupplyPressure:
      return sensors.supply_pressure_Pa;
    case SensorChannel::kReturnPressure:
      return sensors.return_pressure_Pa;
    case SensorChannel::kChamberPressure1:
      return sensors.chamber_pressure_1_Pa;
    case SensorChannel::kChamberPressure2:
      break;
  }
  return sensors.chamber_pressure_2_Pa;
}

void FaultInjectingBackend::Params::describe(config::FieldVisitor& v) {
  const config::Range rate{0.0, 1.0};
  const config::Range duration{1.0, 1e9};
  v.integer("seed", seed, {0.0, static_cast<double>(std::numeric_limits<int>::max())});
  v.number("drop_rate", drop_rate, rate);
  v.number("corrupt_rate", corrupt_rate, rate);
  v.number("device_fault_rate", device_fault_rate, rate);
  v.number("delay_rate", delay_rate, rate);
  v.integer("delay_cycles", delay_cycles, {1.0, kMaxDelayCycles});
  v.integer("delay_duration_cycles", delay_duration_cycles, duration);
  v.number("freeze_rate", freeze_rate, rate);
  v.integer("freeze_duration_cycles", freeze_duration_cycles, duration);
  v.number("link_loss_rate", link_loss_rate, rate);
  v.integer("link_loss_duration_cycles", link_loss_duration_cycles, duration);
}

void FaultInjectingBackend::Params::validate() const {
  config::validate_fields(*this, "fault injection");
}

namespace {

std::vector<ScriptedFault> validated(const FaultInjectingBackend::Params& params,
                                     std::vector<ScriptedFault> script) {
  params.validate();
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < script.size(); ++i) {
    const ScriptedFault& event = script[i];
    const std::string key = "fault injection: script[" + std::to_string(i) + "].";
    if (event.cycles < 1) {
      problems.push_back(config::out_of_range(key + "cycles", 0.0, {1.0, 1e18}));
    }
    const config::Range delay{1.0, FaultInjectingBackend::kMaxDelayCycles};
    if (event.kind == InjectedFault::kDelay &&
        (event.delay_cycles < delay.min || event.delay_cycles > delay.max)) {
      problems.push_back(config::out_of_range(key + "delay_cycles", event.delay_cycles, delay));
    }
    if (event.kind == InjectedFault::kDeviceFault && event.device_status == 0) {
      problems.push_back(key + "device_status = 0 sets no fault bit (must be non-zero)");
    }
  }
  if (!problems.empty()) throw config::ConfigError(problems);
  return script;
}

}  // namespace

FaultInjectingBackend::FaultInjectingBackend(ActuatorBackend& inner, const Params& params,
                                             std::vector<ScriptedFault> script)
    : inner_(inner),
      params_(params),
      script_(validated(params, std::move(script))),
      random_(static_cast<std::uint64_t>(params.seed)) {}

BackendResult FaultInjectingBackend::activate() {
  random_.seed(static_cast<std::uint64_t>(params_.seed));
  delay_burst_ = freeze_burst_ = loss_burst_ = Burst{};
  newest_ = Entry{};
  history_.fill(Entry{});
  cycle_ = 0;
  consumed_number_ = 0;
  pending_lost_ = 0;
  delivered_ = BackendFrame{};
  have_delivered_ = false;
  freezing_ = false;
  counts_ = InjectionCounts{};
  return inner_.activate();
}

// In [0, 1) from the top 53 bits: the same on every platform (unlike the standard
// distributions, whose algorithms are the library's).
double FaultInjectingBackend::uniform() {
  return static_cast<double>(random_() >> 11) * 0x1.0p-53;
}

void FaultInjectingBackend::start_burst(Burst& burst, double rate, int duration_cycles,
                                        std::uint64_t cycle) {
  const double u = uniform();  // drawn whether or not a burst runs: the schedule stays fixed
  if (!burst.runs(cycle) && u < rate) {
    burst.end = cycle + static_cast<std::uint64_t>(duration_cycles);
  }
}

FaultInjectingBackend::Active FaultInjectingBackend::scheduled(std::uint64_t cycle) {
  const Params& p = params_;
  Active active;
  active.drop = uniform() < p.drop_rate;
  const double corrupt = uniform();
  const double non_finite = uniform();
  const double channel = uniform();
  if (corrupt < p.corrupt_rate) {
    active.corrupt = true;
    active.corrupt_non_finite = non_finite < 0.5;
    active.channel = static_cast<SensorChannel>(
        std::min(kSensorChannelCount - 1, static_cast<int>(channel * kSensorChannelCount)));
  }
  if (uniform() < p.device_fault_rate) active.device_status = kRandomDeviceStatus;
  start_burst(delay_burst_, p.delay_rate, p.delay_duration_cycles, cycle);
  start_burst(freeze_burst_, p.freeze_rate, p.freeze_duration_cycles, cycle);
  start_burst(loss_burst_, p.link_loss_rate, p.link_loss_duration_cycles, cycle);
  if (delay_burst_.runs(cycle)) active.delay_cycles = p.delay_cycles;
  active.freeze = freeze_burst_.runs(cycle);
  active.link_loss = loss_burst_.runs(cycle);

  for (const ScriptedFault& event : script_) {
    if (cycle < event.first_cycle || cycle - event.first_cycle >= event.cycles) continue;
    switch (event.kind) {
      case InjectedFault::kDrop:
        active.drop = true;
        break;
      case InjectedFault::kDelay:
        active.delay_cycles = std::max(active.delay_cycles, event.delay_cycles);
        break;
      case InjectedFault::kFreeze:
        active.freeze = true;
        break;
      case InjectedFault::kCorruptNonFinite:
      case InjectedFault::kCorruptOutOfRange:
        active.corrupt = true;
        active.corrupt_non_finite = event.kind == InjectedFault::kCorruptNonFinite;
        active.channel = event.channel;
        break;
      case InjectedFault::kDeviceFault:
        active.device_status |= event.device_status;
        break;
      case InjectedFault::kLinkLoss:
        active.link_loss = true;
        break;
    }
  }
  return active;
}

ReadStatus FaultInjectingBackend::read(std::int64_t now_ns, BackendFrame& frame) {
  const std::uint64_t cycle = cycle_++;
  ++counts_.reads;
  const ReadStatus inner_status = inner_.read(now_ns, newest_.frame);
  const bool inner_new =
      inner_status == ReadStatus::kFresh || inner_status == ReadStatus::kDeviceFault;
  if (inner_new) {
    ++newest_.number;
    newest_.status = inner_status;
  }
  history_[cycle % history_.size()] = newest_;

  const Active active = scheduled(cycle);
  if (!active.freeze) freezing_ = false;
  if (active.link_loss) {
    consumed_number_ = newest_.number;  // reported by this kLost, never again
    ++counts_.lost;
    return ReadStatus::kLost;
  }
  const auto delay = static_cast<std::uint64_t>(active.delay_cycles);
  const Entry* source = cycle >= delay ? &history_[(cycle - delay) % history_.size()] : nullptr;
  if (source == nullptr || source->number <= consumed_number_) {
    if (inner_status == ReadStatus::kLost) return ReadStatus::kLost;
    if (inner_new) ++counts_.stale;  // a delay holds the new frame back
    return stale(frame);
  }
  if (active.drop) {
    consumed_number_ = source->number;
    ++pending_lost_;
    ++counts_.dropped;
    if (inner_new) ++counts_.stale;
    return stale(frame);
  }
  return deliver(*source, active, frame);
}

ReadStatus FaultInjectingBackend::stale(BackendFrame& frame) const {
  if (have_delivered_) frame = delivered_;
  return ReadStatus::kStale;
}

ReadStatus FaultInjectingBackend::deliver(const Entry& source, const Active& active,
                                          BackendFrame& frame) {
  BackendFrame out = source.frame;
  out.frames_lost += pending_lost_;
  pending_lost_ = 0;
  consumed_number_ = source.number;
  if (source.number < newest_.number) ++counts_.delayed;
  if (active.freeze) {
    if (!freezing_) {
      frozen_sensors_ = have_delivered_ ? delivered_.sensors : out.sensors;
      freezing_ = true;
    }
    const double time_s = out.sensors.time_s;
    out.sensors = frozen_sensors_;
    out.sensors.time_s = time_s;
    ++counts_.frozen;
  }
  if (active.corrupt) {
    channel_value(out.sensors, active.channel) =
        active.corrupt_non_finite ? std::numeric_limits<double>::quiet_NaN() : kOutOfRangeValue;
    ++counts_.corrupted;
  }
  ReadStatus status = source.status;
  if (active.device_status != 0) {
    out.device_status |= active.device_status;
    status = ReadStatus::kDeviceFault;
    ++counts_.device_faults;
  }
  delivered_ = out;
  have_delivered_ = true;
  frame = out;
  return status;
}

}  // namespace isa::plant
