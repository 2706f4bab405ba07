#include "isa/supervision/link_check.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace isa::supervision {

void LinkCheck::Params::describe(config::FieldVisitor& v) {
  v.integer("max_missed_frames", max_missed_frames, {1.0, 100000.0});
}

void LinkCheck::Params::validate() const {
  config::validate_fields(*this, "link check");
}

namespace {

const LinkCheck::Params& validated(const LinkCheck::Params& params, double frame_period_s,
                                   double cycle_period_s) {
  params.validate();
  std::vector<std::string> problems;
  for (const auto& [name, value] :
       {std::pair{"frame_period_s", frame_period_s}, std::pair{"cycle_period_s", cycle_period_s}}) {
    if (!(std::isfinite(value) && value > 0.0)) {
      problems.push_back(std::string("link check: ") + name + " = " + config::format_number(value) +
                         " must be positive and finite");
    }
  }
  if (!problems.empty()) throw config::ConfigError(problems);
  return params;
}

}  // namespace

LinkCheck::LinkCheck(const Params& params, double frame_period_s, double cycle_period_s)
    : params_(validated(params, frame_period_s, cycle_period_s)),
      frame_period_s_(frame_period_s),
      cycles_per_frame_(
          static_cast<int>(std::max(1.0, std::round(frame_period_s / cycle_period_s)))),
      limit_cycles_(static_cast<std::int64_t>(params.max_missed_frames) * cycles_per_frame_) {}

service::FaultSet LinkCheck::step(plant::ReadStatus status, const plant::BackendFrame& frame,
                                  std::int64_t now_ns) {
  ++counts_.cycles;
  const bool device_fault_before = device_fault_;
  switch (status) {
    case plant::ReadStatus::kFresh:
    case plant::ReadStatus::kDeviceFault:
      if (status == plant::ReadStatus::kFresh) {
        ++counts_.fresh;
      } else {
        ++counts_.device_faults;
      }
      counts_.frames_lost += frame.frames_lost;
      missed_cycles_ = 0;
      device_fault_ = status == plant::ReadStatus::kDeviceFault;
      have_frame_ = true;
      receipt_ns_ = frame.receipt_ns;
      break;
    case plant::ReadStatus::kStale:
      ++counts_.stale;
      ++missed_cycles_;
      break;
    case plant::ReadStatus::kLost:
      ++counts_.lost_reads;
      ++counts_.frames_lost;
      ++missed_cycles_;
      break;
  }
  if (have_frame_) {
    frame_age_ns_ = now_ns - receipt_ns_;
    max_frame_age_ns_ = std::max(max_frame_age_ns_, frame_age_ns_);
  }

  const bool missing = missed_cycles_ >= limit_cycles_;
  const service::FaultSet before = present_;
  present_ = missing || device_fault_ ? service::bit(service::Fault::kBackendLink) : 0;
  if (present_ == 0) {
    reason_.clear();
  } else if (device_fault_ && !device_fault_before) {
    describe_device(frame.device_status);
  } else if (before == 0) {
    describe_missed();
  }
  return present_;
}

void LinkCheck::describe_missed() {
  reason_.clear();
  reason_ << "backend link: no fresh frame for " << Integer{missed_cycles_ / cycles_per_frame_}
          << " frame periods of " << frame_period_s_ * 1e6 << " us (limit "
          << Integer{params_.max_missed_frames} << ")";
}

void LinkCheck::describe_device(std::uint32_t status_word) {
  reason_.clear();
  reason_ << "backend link: device status " << Hex{status_word} << " (device fault)";
}

void LinkCheck::reset() {
  counts_ = Counts{};
  missed_cycles_ = 0;
  device_fault_ = false;
  have_frame_ = false;
  receipt_ns_ = 0;
  frame_age_ns_ = 0;
  max_frame_age_ns_ = 0;
  present_ = 0;
  reason_.clear();
}

}  // namespace isa::supervision
