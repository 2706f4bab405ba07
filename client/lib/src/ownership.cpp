// Claim and release (isa.idl OwnershipRequest / OwnershipStatus). The answer is the
// OwnershipStatus whose last_client_id / last_request_id are ours: only the service's answer
// to this request counts. OwnershipStatus is transient-local, so an older one (another
// client's request, or the state before ours) can arrive after we sent: it proves nothing
// about a release (issue 10 item 11: a non-owner's release was reported done from a late
// status that showed someone else as owner). One exception, for a claim: a status naming us
// as the owner can only follow our own claim, so it answers a claim whose own status another
// client's request replaced first (OwnershipStatus is keep-last 1 per actuator).
#include <algorithm>

#include "client_impl.hpp"
#include "isa/client/text.hpp"
#include "isa/idl/bounded_text.hpp"

namespace isa::client {

namespace {

std::optional<OwnershipResult> answer_from(const isa_v2_OwnershipStatus& status,
                                           std::uint64_t client_id, std::uint64_t request_id,
                                           isa_v2_OwnershipAction action) {
  OwnershipResult result;
  result.owner_client_id = status.owner_client_id;
  result.owner_name = text_of(status.owner_name);
  if (status.last_client_id == client_id && status.last_request_id == request_id) {
    result.code = status.last_code;
    result.reason = text_of(status.last_reason);
    return result;
  }
  if (action == isa_v2_OWNERSHIP_CLAIM && status.owner_client_id == client_id) {
    result.code = isa_v2_RESULT_ACCEPTED;
    return result;
  }
  return std::nullopt;
}

}  // namespace

std::vector<isa_v2_OwnershipStatus> Client::Impl::take_ownerships() {
  std::vector<isa_v2_OwnershipStatus> arrived;
  while (ownership_reader.take() > 0) {
    ownership_reader.for_each_valid([&](const isa_v2_OwnershipStatus& s, const dds_sample_info_t&) {
      ownerships[s.actuator_id] = s;
      arrived.push_back(s);
    });
    if (ownership_reader.count() < ownership_reader.capacity()) break;
  }
  return arrived;
}

OwnershipResult Client::Impl::ownership_request(std::uint32_t actuator_id,
                                                isa_v2_OwnershipAction action,
                                                std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  require_actuator(actuator_id, deadline);
  if (!ownership_writer) {
    ownership_request_topic = std::make_unique<idl::Topic<isa_v2_OwnershipRequest>>(participant);
    ownership_writer = std::make_unique<idl::Writer<isa_v2_OwnershipRequest>>(
        participant, *ownership_request_topic);
  }
  if (!ownership_writer->wait_for_readers(1, remaining_ns(deadline)))
    throw TimeoutError("no service reads isa/v2/ownership_request on this domain");
  take_ownerships();  // what arrived before the request cannot answer it

  isa_v2_OwnershipRequest request{};
  request.actuator_id = actuator_id;
  request.client_id = client_id;
  request.request_id = ++last_request_id;
  request.action = action;
  idl::copy_text(request.client_name, name);
  const dds_return_t rc = ownership_writer->write(request);
  if (rc < 0)
    throw ClientError(std::string("writing isa/v2/ownership_request: ") + idl::error_text(rc));

  for (;;) {
    for (const isa_v2_OwnershipStatus& status : take_ownerships()) {
      if (status.actuator_id != actuator_id) continue;
      if (auto answer = answer_from(status, client_id, request.request_id, action)) return *answer;
    }
    if (!ownership_wait.wait_until(deadline))
      throw no_answer(action == isa_v2_OWNERSHIP_CLAIM ? "claim" : "release", request.request_id,
                      timeout);
  }
}

OwnershipResult Client::claim(std::uint32_t actuator_id, std::chrono::nanoseconds timeout) {
  return impl_->ownership_request(actuator_id, isa_v2_OWNERSHIP_CLAIM, timeout);
}

OwnershipResult Client::release(std::uint32_t actuator_id, std::chrono::nanoseconds timeout) {
  return impl_->ownership_request(actuator_id, isa_v2_OWNERSHIP_RELEASE, timeout);
}

}  // namespace isa::client
