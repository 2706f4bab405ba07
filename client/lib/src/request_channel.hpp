// One request/result topic pair of a client: the request writer, the result reader (created
// together, before anything is sent, as isa.idl requires for volatile results), and the
// results addressed to this client, kept per request_id until the caller forgets them.
//
// Results are keyed by actuator_id only and go to every client: an answer is ours when its
// client_id is ours, and belongs to the request whose request_id it echoes. Keeping them per
// request_id means one wait never swallows the answer another one needs (a MOTION_STOP's
// ACCEPTED and the ABORTED of the sine it stops arrive together).
//
// Several services may share a domain, each hosting its own actuators, and every one of them
// answers: those that do not host the actuator with REJECTED_UNKNOWN_ACTUATOR. Those answers
// are kept aside: the caller waits for the hosting service's answer, and falls back on one of
// them only when no other comes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "isa/client/errors.hpp"
#include "isa/idl/dds.hpp"
#include "reader_wait.hpp"

namespace isa::client {

// Is `result` an answer to a request of client `client_id`? (Every result type has the field.)
template <class Sample>
bool addressed_to(const Sample& result, std::uint64_t client_id) {
  return result.client_id == client_id;
}

template <class Request, class Sample, class Outcome>
class RequestChannel {
 public:
  using Convert = Outcome (*)(const Sample&);
  static constexpr std::size_t kResultBatch = 16;  // the results' keep-last depth

  RequestChannel(const idl::Participant& participant, std::uint64_t client_id, Convert convert)
      : request_topic_(participant),
        result_topic_(participant),
        writer_(participant, request_topic_),
        reader_(participant, result_topic_, kResultBatch),
        wait_(participant, reader_.handle()),
        client_id_(client_id),
        convert_(convert) {}

  // Waits for a service to read our requests and answer on the result topic. Throws
  // TimeoutError naming the topic if none does by `deadline`.
  void connect(Clock::time_point deadline) {
    if (connected_) return;
    const char* request_topic = idl::profile_of<Request>().name;
    const char* result_topic = idl::profile_of<Sample>().name;
    if (!writer_.wait_for_readers(1, remaining_ns(deadline)))
      throw TimeoutError(std::string("no service reads ") + request_topic +
                         " on this domain (is isa-service running?)");
    if (!reader_.wait_for_writers(1, remaining_ns(deadline)))
      throw TimeoutError(std::string("no service writes ") + result_topic + " on this domain");
    connected_ = true;
  }

  void send(const Request& request) {
    const dds_return_t rc = writer_.write(request);
    if (rc < 0)
      throw ClientError(std::string("writing ") + idl::profile_of<Request>().name + ": " +
                        idl::error_text(rc));
  }

  // Takes every waiting result; ours are kept under their request_id.
  void collect() {
    while (reader_.take() > 0) {
      reader_.for_each_valid([&](const Sample& sample, const dds_sample_info_t&) {
        if (!addressed_to(sample, client_id_)) return;
        if (sample.code == isa_v2_RESULT_REJECTED_UNKNOWN_ACTUATOR) {
          not_hosted_.emplace(sample.request_id, convert_(sample));
        } else {
          received_[sample.request_id].push_back(convert_(sample));
        }
      });
      if (reader_.count() < reader_.capacity()) break;
    }
  }

  // The results of `request_id` received so far, in arrival order.
  const std::vector<Outcome>& results(std::uint64_t request_id) { return received_[request_id]; }

  // Waits until done(results(request_id)) holds: true, or false when the deadline passed.
  template <class Done>
  bool wait_until(std::uint64_t request_id, Clock::time_point deadline, Done&& done) {
    for (;;) {
      collect();
      if (done(results(request_id))) return true;
      if (!wait_.wait_until(deadline)) {
        collect();
        return done(results(request_id));
      }
    }
  }

  // The first answer to `request_id`, waiting until `deadline` for it; a not-hosted answer
  // only if no other came by then; nullopt if none came at all.
  std::optional<Outcome> first_answer(std::uint64_t request_id, Clock::time_point deadline) {
    if (wait_until(request_id, deadline, [](const auto& results) { return !results.empty(); }))
      return results(request_id).front();
    return not_hosted(request_id);
  }

  // A REJECTED_UNKNOWN_ACTUATOR answer to `request_id`, if one came (from a service that does
  // not host the actuator).
  std::optional<Outcome> not_hosted(std::uint64_t request_id) const {
    const auto it = not_hosted_.find(request_id);
    if (it == not_hosted_.end()) return std::nullopt;
    return it->second;
  }

  void forget(std::uint64_t request_id) {
    received_.erase(request_id);
    not_hosted_.erase(request_id);
  }

 private:
  idl::Topic<Request> request_topic_;
  idl::Topic<Sample> result_topic_;
  idl::Writer<Request> writer_;
  idl::Reader<Sample> reader_;
  ReaderWait wait_;
  std::uint64_t client_id_;
  Convert convert_;
  bool connected_ = false;
  std::map<std::uint64_t, std::vector<Outcome>> received_;
  std::map<std::uint64_t, Outcome> not_hosted_;
};

}  // namespace isa::client
