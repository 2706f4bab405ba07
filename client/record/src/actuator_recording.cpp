#include "isa/record/actuator_recording.hpp"

#include <cstdio>
#include <utility>

namespace isa::record {

namespace {
constexpr std::size_t kNoticeLength = 256;
}  // namespace

template <class... Values>
void ActuatorRecording::notice(const char* format, Values... values) {
  char text[kNoticeLength];
  const int prefix = std::snprintf(text, sizeof text, "actuator %u: ", actuator_id_);
  std::snprintf(text + prefix, sizeof text - prefix, format, values...);
  notices_.emplace_back(text);
}

ActuatorRecording::ActuatorRecording(std::uint32_t actuator_id, const RecordingOptions& options)
    : actuator_id_(actuator_id), options_(options) {
  waiting_.reserve(kMaxWaitingSamples);
}

void ActuatorRecording::on_status(const isa_v2_Status& status, std::int64_t now_ns) {
  if (!conflict_.empty()) return;
  status_ = status;
  // The next row opens a file whose header states the new provenance.
  if (file_ && !(file_status_ && same_provenance(*file_status_, status))) {
    file_->close();
    file_.reset();
  }
  if (!waiting_.empty()) write_waiting(now_ns);
}

void ActuatorRecording::on_telemetry(const isa_v2_Telemetry& sample, std::int64_t now_ns) {
  if (!conflict_.empty()) return;
  if (silent_) {
    notice("telemetry back after %.1f s", static_cast<double>(now_ns - last_sample_ns_) * 1e-9);
    silent_ = false;
  }
  last_sample_ns_ = now_ns;
  if (file_ || status_) {
    write(sample, now_ns);
    return;
  }
  if (waiting_.empty()) waiting_since_ns_ = now_ns;
  waiting_.push_back(sample);
  if (waiting_.size() >= kMaxWaitingSamples) write_waiting(now_ns);
}

void ActuatorRecording::on_conflict(const std::string& who, std::int64_t now_ns) {
  if (!conflict_.empty()) return;
  conflict_ = who;
  finish(now_ns);
  notice("%s: recording stopped, so that no file mixes two sources", who.c_str());
}

std::vector<std::string> ActuatorRecording::take_notices() {
  return std::exchange(notices_, {});
}

void ActuatorRecording::poll(std::int64_t now_ns) {
  if (!silent_ && last_sample_ns_ >= 0 && conflict_.empty() &&
      now_ns - last_sample_ns_ >= kSilence_ns) {
    silent_ = true;
    ++silences_;
    notice("no telemetry for %.1f s: the source is silent",
           static_cast<double>(now_ns - last_sample_ns_) * 1e-9);
  }
  if (!waiting_.empty() && now_ns - waiting_since_ns_ >= options_.status_wait_ns)
    write_waiting(now_ns);
  if (file_) file_->flush_if_due(now_ns);
}

void ActuatorRecording::finish(std::int64_t now_ns) {
  if (!waiting_.empty()) write_waiting(now_ns);
  if (file_) file_->close();
}

ActuatorSummary ActuatorRecording::summary() const {
  return {actuator_id_,      status_ ? std::string(status_->actuator_name) : std::string(),
          sequence_.stats(), files_,
          silences_,         conflict_};
}

void ActuatorRecording::open_next_file(std::int64_t now_ns) {
  if (file_) file_->close();
  char name[64];
  std::snprintf(name, sizeof name, "actuator%u-%03u.csv", static_cast<unsigned>(actuator_id_),
                next_file_index_);
  const std::string path = options_.output_prefix + name;
  file_ = std::make_unique<RecordingFile>(
      path, header_block(actuator_id_, status_, options_.info, next_file_index_), options_.flush,
      now_ns);
  file_status_ = status_;
  ++next_file_index_;
  files_.push_back(path);
}

void ActuatorRecording::write_waiting(std::int64_t now_ns) {
  for (const isa_v2_Telemetry& sample : waiting_) write(sample, now_ns);
  waiting_.clear();
}

void ActuatorRecording::write(const isa_v2_Telemetry& sample, std::int64_t now_ns) {
  const std::string_view row = format_row(sample, row_);
  if (!file_ || rotation_due(row.size(), now_ns)) open_next_file(now_ns);
  file_->append_row(row, now_ns);
  sequence_.observe(sample.sequence_number);
}

bool ActuatorRecording::rotation_due(std::size_t row_bytes, std::int64_t now_ns) const {
  if (file_->rows() == 0) return false;
  const RotationPolicy& rotation = options_.rotation;
  if (rotation.max_bytes > 0 && file_->size_bytes() + row_bytes > rotation.max_bytes) return true;
  return rotation.max_duration_ns > 0 && now_ns - file_->opened_ns() >= rotation.max_duration_ns;
}

}  // namespace isa::record
