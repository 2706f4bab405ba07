#include "reader_wait.hpp"

#include <string>

#include "isa/client/errors.hpp"

namespace isa::client {

namespace {
constexpr dds_attach_t kReaderToken = 1;
constexpr dds_attach_t kConditionToken = 2;
}  // namespace

ReaderWait::ReaderWait(const idl::Participant& participant, dds_entity_t reader)
    : waitset_(participant),
      read_condition_(
          idl::check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition")) {
  waitset_.attach(read_condition_, kReaderToken);
}

ReaderWait::~ReaderWait() {
  dds_delete(read_condition_);
}

void ReaderWait::attach(dds_entity_t condition) {
  waitset_.attach(condition, kConditionToken);
}

bool ReaderWait::wait_until(Clock::time_point deadline) {
  const dds_return_t rc = waitset_.wait(remaining_ns(deadline));
  if (rc < 0) throw ClientError(std::string("dds_waitset_wait: ") + idl::error_text(rc));
  return rc > 0;
}

dds_duration_t remaining_ns(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
  return left.count() > 0 ? left.count() : 0;
}

}  // namespace isa::client
