#include "actuator.hpp"

#include <algorithm>

#include "isa/service/closed_loop_params.hpp"

namespace isa::daemon {

Actuator::Actuator(const service::ActuatorConfig& config, const service::RtOptions& rt)
    : config_(config),
      plant_(config.plant),
      loop_(plant_, service::closed_loop_params(config, rt)) {}

std::string Actuator::start_backend() {
  if (plant_.configure() != plant::BackendResult::kOk ||
      plant_.activate() != plant::BackendResult::kOk)
    return std::string(plant_.error());
  return {};
}

void Actuator::publish_motion_events() {
  for (const MotionUpdate& event : loop_.motion_events()) {
    const auto points = loop_.pipeline().motion().sweep_points();
    if (event.phase == motion::MotionPhase::kCompleted && !points.empty()) {  // a sweep's
      SweepResult result;
      result.tag = event.tag;
      result.count = static_cast<std::uint32_t>(points.size());
      std::copy(points.begin(), points.end(), result.points.begin());
      sweep_out.write(result);
    }
    // A full queue loses the update (the DDS side drains it every few ms; 64 deep).
    motion_out.try_push(event);
  }
}

void Actuator::step(const rt::CycleInfo& info, service::FaultSet loop_faults,
                    TelemetrySample* telemetry) {
  const loop::LoopSample& sample = loop_.step(info, loop_faults);
  publish_motion_events();
  if (telemetry == nullptr) return;
  telemetry->sequence_number = ++telemetry_sequence_;
  telemetry->loop = sample;
  RtFeedback feedback{loop_.epoch(),
                      loop_.at_rest(),
                      sample.active_faults,
                      loop_.latched_faults(),
                      {},
                      loop_.refused_setpoints(),
                      loop_.link().counts(),
                      loop_.link().max_frame_age_ns()};
  const std::string_view reason = loop_.fault_reason();
  std::copy_n(reason.begin(), std::min(reason.size(), feedback.fault_reason.size() - 1),
              feedback.fault_reason.begin());
  feedback_out.write(feedback);
}

}  // namespace isa::daemon
