#include "isa/record/recorder.hpp"

#include <utility>

namespace isa::record {

Recorder::Recorder(RecordingOptions options, std::set<std::uint32_t> actuators)
    : options_(std::move(options)), actuators_(std::move(actuators)) {}

void Recorder::on_status(const isa_v2_Status& status, std::int64_t now_ns) {
  if (ActuatorRecording* r = recording(status.actuator_id)) r->on_status(status, now_ns);
}

void Recorder::on_telemetry(const isa_v2_Telemetry& sample, std::int64_t now_ns) {
  if (ActuatorRecording* r = recording(sample.actuator_id)) r->on_telemetry(sample, now_ns);
}

void Recorder::poll(std::int64_t now_ns) {
  for (auto& [id, r] : recordings_) r.poll(now_ns);
}

void Recorder::on_conflict(std::uint32_t actuator_id, const std::string& who, std::int64_t now_ns) {
  if (ActuatorRecording* r = recording(actuator_id)) r->on_conflict(who, now_ns);
}

std::vector<std::string> Recorder::take_notices() {
  std::vector<std::string> notices;
  for (auto& [id, r] : recordings_)
    for (std::string& notice : r.take_notices()) notices.push_back(std::move(notice));
  return notices;
}

void Recorder::finish(std::int64_t now_ns) {
  for (auto& [id, r] : recordings_) r.finish(now_ns);
}

std::vector<ActuatorSummary> Recorder::summary() const {
  std::vector<ActuatorSummary> result;
  for (const auto& [id, r] : recordings_) result.push_back(r.summary());
  return result;
}

ActuatorRecording* Recorder::recording(std::uint32_t actuator_id) {
  if (!actuators_.empty() && !actuators_.contains(actuator_id)) return nullptr;
  auto it = recordings_.find(actuator_id);
  if (it == recordings_.end())
    it = recordings_.try_emplace(actuator_id, actuator_id, options_).first;
  return &it->second;
}

}  // namespace isa::record
