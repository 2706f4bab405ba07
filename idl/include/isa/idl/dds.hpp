// A thin C++ RAII layer over the Cyclone DDS 0.10 C API, for the topics of isa.idl.
//
//   Participant p(domain);  Topic<isa_v2_Status> t(p);  Writer<isa_v2_Status> w(p, t);
//
// Each entity owns its handle and deletes it (dds_delete) when destroyed; deleting a
// participant also deletes its children, after which their own delete is a harmless no-op.
// Topic, writer and reader take their name and QoS from the one table (qos.hpp).
//
// Errors: constructors throw DdsError (the call and dds_strretcode) through check(); the
// hot-path calls (write, take, wait, trigger) never throw and return Cyclone's code
// (negative: an error, describe it with error_text()). Which calls are RT-safe: none of
// them; the service's RT thread never calls DDS (design.md).
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "isa/idl/qos.hpp"
#include "isa/idl/types.hpp"

namespace isa::idl {

class DdsError : public std::runtime_error {
 public:
  DdsError(dds_return_t code, const std::string& what);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Cyclone's text for a return code ("Timeout", "Bad Parameter", ...).
const char* error_text(dds_return_t code);

// The one check of construction-time calls: returns `rc` if it is not negative, else throws
// DdsError("<what>: <dds_strretcode>"). Entity handles are positive return codes.
dds_return_t check(dds_return_t rc, const char* what);

// Owns one entity handle. Move-only.
class Entity {
 public:
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  ~Entity();

  dds_entity_t handle() const { return handle_; }

 protected:
  explicit Entity(dds_entity_t handle) : handle_(handle) {}

 private:
  dds_entity_t handle_;
};

// A domain participant. The domain's configuration comes from CYCLONEDDS_URI.
class Participant : public Entity {
 public:
  explicit Participant(dds_domainid_t domain);
};

// Wakes a WaitSet from another thread (clean shutdown).
class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& participant);
  dds_return_t trigger() { return dds_set_guardcondition(handle(), true); }
  dds_return_t reset() { return dds_set_guardcondition(handle(), false); }
  bool triggered() const;
};

// Blocks a non-RT thread until an attached entity's enabled status (or a guard condition)
// triggers, or the timeout passes.
class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& participant);
  // `token` is what wait() reports for this entity. Throws DdsError.
  void attach(dds_entity_t entity, dds_attach_t token);
  void detach(dds_entity_t entity);
  // Returns the number of triggered entities (0: timeout), their tokens in triggered(); or a
  // negative code. Timeout in ns (DDS_INFINITY: forever).
  dds_return_t wait(dds_duration_t timeout_ns);
  dds_attach_t triggered(std::size_t i) const { return triggered_[i]; }

 private:
  std::vector<dds_attach_t> triggered_;
};

// Waits (on a waitset, no polling) until the writer has at least `count` matched readers:
// true when it has, false on timeout. Throws DdsError on a DDS failure.
bool wait_for_publication_matched(dds_entity_t writer, std::int32_t count,
                                  dds_duration_t timeout_ns);
bool wait_for_subscription_matched(dds_entity_t reader, std::int32_t count,
                                   dds_duration_t timeout_ns);

template <class T>
class Topic : public Entity {
 public:
  explicit Topic(const Participant& participant) : Entity(create(participant)) {}

 private:
  static dds_entity_t create(const Participant& participant) {
    const QosProfile& profile = profile_of<T>();
    const Qos qos = make_qos(profile);
    return check(dds_create_topic(participant.handle(), TopicTraits<T>::descriptor(), profile.name,
                                  qos.get(), nullptr),
                 profile.name);
  }
};

template <class T>
class Writer : public Entity {
 public:
  using Sample = T;

  Writer(const Participant& participant, const Topic<T>& topic)
      : Entity(check(dds_create_writer(participant.handle(), topic.handle(),
                                       make_qos(profile_of<T>()).get(), nullptr),
                     "dds_create_writer")) {}

  dds_return_t write(const T& sample) { return dds_write(handle(), &sample); }
  // Tells readers the instance of `key_holder` (only its key fields matter) is gone.
  dds_return_t dispose(const T& key_holder) { return dds_dispose(handle(), &key_holder); }
  bool wait_for_readers(std::int32_t count, dds_duration_t timeout_ns) const {
    return wait_for_publication_matched(handle(), count, timeout_ns);
  }
};

// Whether a reader takes the samples its own participant writes (kIgnore: a process that
// writes a topic and reads it for other writers only, as the service reads Status).
enum class LocalSamples { kTake, kIgnore };

// The reader QoS of a profile, with `local` applied (Cyclone's ignore-local, per participant).
Qos reader_qos(const QosProfile& profile, LocalSamples local);

// Reader with a take buffer of max_samples samples allocated at construction: take() fills
// it without allocating (for types with sequences Cyclone reuses the buffers it grew once).
template <class T>
class Reader : public Entity {
 public:
  Reader(const Participant& participant, const Topic<T>& topic, std::size_t max_samples,
         LocalSamples local = LocalSamples::kTake)
      : Entity(check(dds_create_reader(participant.handle(), topic.handle(),
                                       reader_qos(profile_of<T>(), local).get(), nullptr),
                     "dds_create_reader")),
        samples_(max_samples),
        pointers_(max_samples),
        infos_(max_samples) {
    if (max_samples == 0) throw DdsError(DDS_RETCODE_BAD_PARAMETER, "Reader: max_samples = 0");
    for (std::size_t i = 0; i < max_samples; ++i) pointers_[i] = &samples_[i];
  }
  ~Reader() {
    for (T& sample : samples_)
      dds_sample_free(&sample, TopicTraits<T>::descriptor(), DDS_FREE_CONTENTS);
  }
  Reader(Reader&&) = delete;  // pointers_ point into samples_

  // Takes up to capacity() samples: returns how many (0: none) or a negative code. Samples
  // without valid data (instance disposed, no writers) are included: check valid(i).
  dds_return_t take() {
    const dds_return_t n = dds_take(handle(), pointers_.data(), infos_.data(), samples_.size(),
                                    static_cast<uint32_t>(samples_.size()));
    count_ = n > 0 ? static_cast<std::size_t>(n) : 0;
    return n;
  }
  // Calls f(sample, info) for each sample of the last take() that carries data.
  template <class F>
  void for_each_valid(F&& f) const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (infos_[i].valid_data) f(samples_[i], infos_[i]);
    }
  }

  std::size_t count() const { return count_; }
  std::size_t capacity() const { return samples_.size(); }
  const T& sample(std::size_t i) const { return samples_[i]; }
  const dds_sample_info_t& info(std::size_t i) const { return infos_[i]; }
  bool valid(std::size_t i) const { return infos_[i].valid_data; }

  bool wait_for_writers(std::int32_t count, dds_duration_t timeout_ns) const {
    return wait_for_subscription_matched(handle(), count, timeout_ns);
  }

 private:
  std::vector<T> samples_;
  std::vector<void*> pointers_;
  std::vector<dds_sample_info_t> infos_;
  std::size_t count_ = 0;
};

}  // namespace isa::idl
