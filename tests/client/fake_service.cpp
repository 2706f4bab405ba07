#include "fake_service.hpp"

#include <cstdio>
#include <stdexcept>

namespace isa::client::test {

FakeService::FakeService(dds_domainid_t domain, StateAnswers state, MotionAnswers motion,
                         OwnershipAnswers ownership, AllStopAnswers all_stop)
    : participant_(domain),
      state_(std::move(state)),
      motion_(std::move(motion)),
      ownership_(std::move(ownership)),
      all_stop_(std::move(all_stop)) {
  if (state_) {
    state_reader_ =
        std::make_unique<idl::Reader<isa_v2_StateCommand>>(participant_, state_topic_, 16);
    state_writer_ =
        std::make_unique<idl::Writer<isa_v2_StateCommandResult>>(participant_, state_result_topic_);
  }
  if (motion_) {
    motion_reader_ =
        std::make_unique<idl::Reader<isa_v2_MotionCommand>>(participant_, motion_topic_, 16);
    motion_writer_ =
        std::make_unique<idl::Writer<isa_v2_MotionResult>>(participant_, motion_result_topic_);
  }
  if (ownership_) {
    ownership_reader_ =
        std::make_unique<idl::Reader<isa_v2_OwnershipRequest>>(participant_, ownership_topic_, 16);
    ownership_writer_ = std::make_unique<idl::Writer<isa_v2_OwnershipStatus>>(
        participant_, ownership_status_topic_);
  }
  if (all_stop_) {
    all_stop_reader_ =
        std::make_unique<idl::Reader<isa_v2_AllStop>>(participant_, all_stop_topic_, 16);
    all_stop_writer_ =
        std::make_unique<idl::Writer<isa_v2_AllStopResult>>(participant_, all_stop_result_topic_);
  }
  thread_ = std::thread([this] { serve(); });
}

FakeService::~FakeService() {
  stop_.trigger();
  thread_.join();
}

void FakeService::publish_status(std::uint32_t actuator_id, std::uint64_t instance_id) {
  isa_v2_Status status{};
  status.actuator_id = actuator_id;
  status.service_instance_id = instance_id;
  status.service_pid = static_cast<std::uint32_t>(instance_id);
  std::snprintf(status.service_host, sizeof status.service_host, "fake-host");
  status.state = isa_v2_STATE_DISABLED;
  if (status_writer_.write(status) < 0) throw std::runtime_error("fake Status write failed");
}

std::vector<std::uint64_t> FakeService::request_ids() const {
  std::lock_guard lock(mutex_);
  return request_ids_;
}

void FakeService::serve() {
  idl::WaitSet waitset(participant_);
  std::vector<dds_entity_t> conditions;
  auto watch = [&](dds_entity_t reader) {
    conditions.push_back(idl::check(dds_create_readcondition(reader, DDS_ANY_STATE), "condition"));
    waitset.attach(conditions.back(), static_cast<dds_attach_t>(conditions.size()));
  };
  if (state_reader_) watch(state_reader_->handle());
  if (motion_reader_) watch(motion_reader_->handle());
  if (ownership_reader_) watch(ownership_reader_->handle());
  if (all_stop_reader_) watch(all_stop_reader_->handle());
  waitset.attach(stop_.handle(), 0);
  auto note = [&](std::uint64_t request_id) {
    std::lock_guard lock(mutex_);
    request_ids_.push_back(request_id);
  };

  while (!stop_.triggered()) {
    waitset.wait(DDS_SECS(1));
    if (state_reader_ && state_reader_->take() > 0) {
      state_reader_->for_each_valid([&](const isa_v2_StateCommand& c, const dds_sample_info_t&) {
        note(c.request_id);
        for (const isa_v2_StateCommandResult& r : state_(c)) state_writer_->write(r);
      });
    }
    if (motion_reader_ && motion_reader_->take() > 0) {
      motion_reader_->for_each_valid([&](const isa_v2_MotionCommand& c, const dds_sample_info_t&) {
        note(c.request_id);
        for (MotionAnswer& a : motion_(c)) {
          isa_v2_MotionResult r{};
          r.actuator_id = c.actuator_id;
          r.client_id = c.client_id;
          r.request_id = a.request_id;
          r.code = a.code;
          r.sweep._buffer = a.sweep.data();
          r.sweep._length = r.sweep._maximum = static_cast<std::uint32_t>(a.sweep.size());
          r.sweep._release = false;
          motion_writer_->write(r);
        }
      });
    }
    if (ownership_reader_ && ownership_reader_->take() > 0) {
      ownership_reader_->for_each_valid(
          [&](const isa_v2_OwnershipRequest& request, const dds_sample_info_t&) {
            note(request.request_id);
            const std::vector<isa_v2_OwnershipStatus> answers = ownership_(request);
            for (std::size_t i = 0; i < answers.size(); ++i) {
              if (i > 0) std::this_thread::sleep_for(kOwnershipPause);
              ownership_writer_->write(answers[i]);
            }
          });
    }
    if (all_stop_reader_ && all_stop_reader_->take() > 0) {
      all_stop_reader_->for_each_valid([&](const isa_v2_AllStop& stop, const dds_sample_info_t&) {
        note(stop.request_id);
        for (const isa_v2_AllStopResult& r : all_stop_(stop)) all_stop_writer_->write(r);
      });
    }
  }
  for (dds_entity_t c : conditions) dds_delete(c);
}

}  // namespace isa::client::test
