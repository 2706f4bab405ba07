#include "isa/idl/dds.hpp"

namespace isa::idl {
namespace {

// Waits on a waitset attached to `entity` (with `mask` enabled) until matched(entity) is
// true or the deadline passes. Reading a matched status resets its trigger, so each change
// wakes the wait again.
template <class Matched>
bool wait_for_match(dds_entity_t entity, dds_entity_t participant, std::uint32_t mask,
                    dds_duration_t timeout_ns, Matched matched) {
  check(dds_set_status_mask(entity, mask), "dds_set_status_mask");
  const dds_entity_t waitset = check(dds_create_waitset(participant), "dds_create_waitset");
  struct Deleter {
    dds_entity_t waitset;
    ~Deleter() { dds_delete(waitset); }
  } deleter{waitset};
  check(dds_waitset_attach(waitset, entity, 0), "dds_waitset_attach");
  const dds_time_t deadline = timeout_ns == DDS_INFINITY ? DDS_NEVER : dds_time() + timeout_ns;
  for (;;) {
    if (matched(entity)) return true;
    const dds_return_t rc = dds_waitset_wait_until(waitset, nullptr, 0, deadline);
    check(rc, "dds_waitset_wait_until");
    if (rc == 0) return matched(entity);  // timed out
  }
}

}  // namespace

DdsError::DdsError(dds_return_t code, const std::string& what)
    : std::runtime_error(what + ": " + error_text(code)), code_(code) {}

const char* error_text(dds_return_t code) {
  return dds_strretcode(code < 0 ? -code : code);
}

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw DdsError(rc, what);
  return rc;
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

Entity::~Entity() {
  // Already deleted with its parent: dds_delete returns an error, which is fine here.
  if (handle_ > 0) dds_delete(handle_);
}

Participant::Participant(dds_domainid_t domain)
    : Entity(check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant")) {}

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {}

bool GuardCondition::triggered() const {
  bool value = false;
  return dds_read_guardcondition(handle(), &value) == DDS_RETCODE_OK && value;
}

WaitSet::WaitSet(const Participant& participant)
    : Entity(check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {}

void WaitSet::attach(dds_entity_t entity, dds_attach_t token) {
  check(dds_waitset_attach(handle(), entity, token), "dds_waitset_attach");
  triggered_.resize(triggered_.size() + 1);
}

void WaitSet::detach(dds_entity_t entity) {
  check(dds_waitset_detach(handle(), entity), "dds_waitset_detach");
}

dds_return_t WaitSet::wait(dds_duration_t timeout_ns) {
  return dds_waitset_wait(handle(), triggered_.data(), triggered_.size(), timeout_ns);
}

Qos reader_qos(const QosProfile& profile, LocalSamples local) {
  Qos qos = make_qos(profile);
  if (local == LocalSamples::kIgnore) dds_qset_ignorelocal(qos.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return qos;
}

bool wait_for_publication_matched(dds_entity_t writer, std::int32_t count,
                                  dds_duration_t timeout_ns) {
  return wait_for_match(writer, check(dds_get_participant(writer), "dds_get_participant"),
                        DDS_PUBLICATION_MATCHED_STATUS, timeout_ns, [count](dds_entity_t w) {
                          dds_publication_matched_status_t status{};
                          check(dds_get_publication_matched_status(w, &status),
                                "dds_get_publication_matched_status");
                          return static_cast<std::int32_t>(status.current_count) >= count;
                        });
}

bool wait_for_subscription_matched(dds_entity_t reader, std::int32_t count,
                                   dds_duration_t timeout_ns) {
  return wait_for_match(reader, check(dds_get_participant(reader), "dds_get_participant"),
                        DDS_SUBSCRIPTION_MATCHED_STATUS, timeout_ns, [count](dds_entity_t r) {
                          dds_subscription_matched_status_t status{};
                          check(dds_get_subscription_matched_status(r, &status),
                                "dds_get_subscription_matched_status");
                          return static_cast<std::int32_t>(status.current_count) >= count;
                        });
}

}  // namespace isa::idl
