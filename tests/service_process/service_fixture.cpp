#include "service_fixture.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include "loopback.hpp"

extern char** environ;

namespace isa::test {

using idl::Participant;

namespace {

std::uint32_t random_actuator_id() {
  std::random_device random;
  return 1000 + random() % 1'000'000;
}

// The first free domain of 201..230, held (flock) until this process exits: concurrently
// running tests never share one. Starts at a place given by the test's name so that a lone
// run of one test reuses its domain. Fails the test if all 30 are taken.
dds_domainid_t hold_private_domain(const std::string& test_name) {
  constexpr int kFirst = 201, kCount = 30;
  static int held_fd = -1;
  static dds_domainid_t held = 0;
  if (held_fd >= 0) return held;  // one domain per process; its tests run one after another
  const auto start = static_cast<int>(std::hash<std::string>{}(test_name) % kCount);
  for (int i = 0; i < kCount; ++i) {
    const int domain = kFirst + (start + i) % kCount;
    const std::string lock = "/tmp/isa-service-test-domain-" + std::to_string(domain) + ".lock";
    const int fd = open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      held_fd = fd;  // kept open: the lock lasts as long as the process
      held = domain;
      return held;
    }
    close(fd);
  }
  ADD_FAILURE() << "every test domain 201..230 is held by another test process";
  return kFirst;
}

}  // namespace

const std::uint32_t kActuatorId = random_actuator_id();

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

std::optional<int> wait_exit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0) return std::nullopt;
    std::this_thread::sleep_for(10ms);
  }
  return std::nullopt;
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// ---- TestClient -----------------------------------------------------------------------------

TestClient::TestClient(dds_domainid_t domain, std::uint64_t client_id, std::string name,
                       std::uint32_t actuator)
    : client_id_(client_id), name_(std::move(name)), actuator_(actuator), participant_(domain) {}

bool TestClient::connect(std::chrono::milliseconds timeout) {
  const dds_duration_t t = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  return command_writer_.wait_for_readers(1, t) && setpoint_writer_.wait_for_readers(1, t) &&
         tuning_writer_.wait_for_readers(1, t) && ownership_writer_.wait_for_readers(1, t) &&
         result_reader_.wait_for_writers(1, t) && tuning_result_reader_.wait_for_writers(1, t) &&
         ownership_status_reader_.wait_for_writers(1, t) && status_reader_.wait_for_writers(1, t) &&
         motion_writer_.wait_for_readers(1, t) && motion_result_reader_.wait_for_writers(1, t);
}

std::optional<isa_v2_OwnershipStatus> TestClient::ownership(
    isa_v2_OwnershipAction action, std::optional<std::uint32_t> actuator_id) {
  const std::uint32_t actuator = actuator_id.value_or(actuator_);
  isa_v2_OwnershipRequest request{};
  request.actuator_id = actuator;
  request.client_id = client_id_;
  request.request_id = next_request_id();
  request.action = action;
  std::snprintf(request.client_name, sizeof request.client_name, "%s", name_.c_str());
  if (ownership_writer_.write(request) < 0) return std::nullopt;
  std::optional<isa_v2_OwnershipStatus> answer;
  wait_for(ownership_status_reader_, participant_, 10s, [&](const isa_v2_OwnershipStatus& s) {
    if (s.actuator_id != actuator || s.last_client_id != client_id_ ||
        s.last_request_id != request.request_id)
      return false;
    answer = s;
    return true;
  });
  return answer;
}

std::optional<isa_v2_StateCommandResult> TestClient::command(
    isa_v2_StateCommandKind kind, std::optional<std::uint32_t> actuator_id,
    std::optional<std::uint64_t> request_id, std::chrono::milliseconds timeout) {
  const std::uint32_t actuator = actuator_id.value_or(actuator_);
  const isa_v2_StateCommand cmd{actuator, client_id_, request_id.value_or(next_request_id()), kind};
  if (command_writer_.write(cmd) < 0) return std::nullopt;
  std::optional<isa_v2_StateCommandResult> result;
  wait_for(result_reader_, participant_, timeout, [&](const isa_v2_StateCommandResult& r) {
    if (r.actuator_id != actuator || r.client_id != client_id_ || r.request_id != cmd.request_id)
      return false;
    result = r;
    return true;
  });
  return result;
}

std::vector<isa_v2_StateCommandResult> TestClient::command_results(
    isa_v2_StateCommandKind kind, std::size_t count, std::chrono::milliseconds timeout) {
  const isa_v2_StateCommand cmd{actuator_, client_id_, next_request_id(), kind};
  std::vector<isa_v2_StateCommandResult> results;
  if (command_writer_.write(cmd) < 0) return results;
  wait_for(result_reader_, participant_, timeout, [&](const isa_v2_StateCommandResult& r) {
    if (r.actuator_id != actuator_ || r.client_id != client_id_ || r.request_id != cmd.request_id)
      return false;
    results.push_back(r);
    return results.size() >= count;
  });
  return results;
}

std::optional<isa_v2_TuningResult> TestClient::tune(isa_v2_TuningRequest request,
                                                    std::chrono::milliseconds timeout) {
  request.client_id = client_id_;
  if (request.request_id == 0) request.request_id = next_request_id();
  if (tuning_writer_.write(request) < 0) return std::nullopt;
  std::optional<isa_v2_TuningResult> result;
  wait_for(tuning_result_reader_, participant_, timeout, [&](const isa_v2_TuningResult& r) {
    if (r.actuator_id != request.actuator_id || r.client_id != client_id_ ||
        r.request_id != request.request_id)
      return false;
    result = r;
    return true;
  });
  return result;
}

std::optional<MotionOutcome> TestClient::find_motion_result(std::uint64_t request_id,
                                                            bool end) const {
  for (const auto& [id, outcome] : motion_results_) {
    if (id == request_id && (outcome.code != isa_v2_RESULT_ACCEPTED) == end) return outcome;
  }
  return std::nullopt;
}

void TestClient::take_motion_results(std::chrono::milliseconds timeout, std::uint64_t request_id,
                                     bool end) {
  wait_for(motion_result_reader_, participant_, timeout, [&](const isa_v2_MotionResult& r) {
    if (r.client_id != client_id_) return false;
    motion_results_.emplace_back(
        r.request_id,
        MotionOutcome{r.code, r.reason, {r.sweep._buffer, r.sweep._buffer + r.sweep._length}});
    // Waiting for the first result, any result of the request will do.
    return r.request_id == request_id && (!end || r.code != isa_v2_RESULT_ACCEPTED);
  });
}

std::optional<MotionOutcome> TestClient::motion(isa_v2_MotionCommand command, bool until_end,
                                                std::chrono::milliseconds timeout) {
  command.actuator_id = command.actuator_id == 0 ? actuator_ : command.actuator_id;
  command.client_id = client_id_;
  command.request_id = next_request_id();
  if (motion_writer_.write(command) < 0) return std::nullopt;
  // A rejection is the first and only result; an accepted motion's end may come at once.
  take_motion_results(timeout, command.request_id, false);
  std::optional<MotionOutcome> first = find_motion_result(command.request_id, false);
  if (!first) first = find_motion_result(command.request_id, true);
  if (!first || !until_end || first->code != isa_v2_RESULT_ACCEPTED) return first;
  return motion_end(command.request_id, timeout);
}

std::optional<MotionOutcome> TestClient::motion_end(std::uint64_t request_id,
                                                    std::chrono::milliseconds timeout) {
  if (auto seen = find_motion_result(request_id, true)) return seen;
  take_motion_results(timeout, request_id, true);
  return find_motion_result(request_id, true);
}

bool TestClient::claim_and_activate() {
  const auto claimed = ownership(isa_v2_OWNERSHIP_CLAIM);
  if (!claimed || claimed->owner_client_id != client_id_) return false;
  const auto enabled = command(isa_v2_STATE_COMMAND_ENABLE);
  const auto activated = command(isa_v2_STATE_COMMAND_ACTIVATE);
  return enabled && enabled->code == isa_v2_RESULT_ACCEPTED && activated &&
         activated->state_after == isa_v2_STATE_ACTIVE;
}

void TestClient::send_setpoint(double position_m, std::optional<std::uint32_t> actuator_id) {
  const std::uint32_t actuator = actuator_id.value_or(actuator_);
  isa_v2_Setpoint sp{};
  sp.actuator_id = actuator;
  sp.client_id = client_id_;
  sp.sequence_number = ++setpoint_sequence_;
  sp.position_m = position_m;
  sp.use_generator = true;
  setpoint_writer_.write(sp);
}

std::uint64_t TestClient::send_all_stop(std::uint32_t actuator) {
  isa_v2_AllStop stop{};
  stop.actuator_id = actuator;
  stop.client_id = client_id_;
  stop.request_id = next_request_id();
  std::snprintf(stop.client_name, sizeof stop.client_name, "%s", name_.c_str());
  EXPECT_GE(all_stop_writer_.write(stop), 0);
  return stop.request_id;
}

std::vector<isa_v2_AllStopResult> TestClient::all_stop_results(std::uint64_t request_id,
                                                               std::size_t count,
                                                               std::chrono::milliseconds timeout) {
  std::vector<isa_v2_AllStopResult> results;
  wait_for(all_stop_result_reader_, participant_, timeout, [&](const isa_v2_AllStopResult& r) {
    if (r.client_id != client_id_ || r.request_id != request_id) return false;
    results.push_back(r);
    return results.size() >= count;
  });
  return results;
}

std::optional<isa_v2_Status> TestClient::wait_status(
    std::chrono::milliseconds timeout, const std::function<bool(const isa_v2_Status&)>& pred) {
  std::optional<isa_v2_Status> found;
  wait_for(status_reader_, participant_, timeout, [&](const isa_v2_Status& s) {
    if (s.actuator_id != actuator_ || !pred(s)) return false;
    found = s;
    return true;
  });
  return found;
}

std::optional<isa_v2_Telemetry> TestClient::next_telemetry(std::chrono::milliseconds timeout) {
  std::optional<isa_v2_Telemetry> found;
  wait_for(telemetry_reader_, participant_, timeout, [&](const isa_v2_Telemetry& t) {
    if (t.actuator_id != actuator_) return false;
    found = t;
    return true;
  });
  return found;
}

std::optional<isa_v2_Telemetry> TestClient::fresh_telemetry(std::chrono::milliseconds timeout) {
  while (telemetry_reader_.take() > 0) {
  }
  return next_telemetry(timeout);
}

// ---- ServiceProcess -------------------------------------------------------------------------

void ServiceProcess::SetUp() {
  const std::string base = "/tmp/isa-service-test-" + std::to_string(getpid());
  xml_path_ = base + ".xml";
  config_path_ = base + ".yaml";
  idl::test::write_loopback_config(xml_path_);
  // A domain of this process's own (201..230; the in-process DDS tests use 1..200, the client
  // and recorder tests 131..190) and an actuator id of its own: see service_fixture.hpp.
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  domain_ = hold_private_domain(name);
  std::printf("domain %d, actuator id %u\n", domain_, kActuatorId);
  std::string yaml =
      read_text_file(std::string(ISA_SOURCE_DIR) + "/service/service_config/isa-service.yaml");
  ASSERT_FALSE(yaml.empty());
  yaml =
      std::regex_replace(yaml, std::regex("domain_id: 0"), "domain_id: " + std::to_string(domain_));
  yaml = std::regex_replace(yaml, std::regex("priority: 80"), "priority: 0");
  yaml = std::regex_replace(yaml, std::regex("lock_memory: true"), "lock_memory: false");
  yaml = std::regex_replace(
      yaml, std::regex("plant_parameters: default"),
      "plant_parameters: " + std::string(ISA_SOURCE_DIR) + "/plant/config/isa-plant.yaml");
  const std::string with_id = std::regex_replace(yaml, std::regex("- id: 1 "),
                                                 "- id: " + std::to_string(kActuatorId) + " ");
  ASSERT_NE(with_id, yaml) << "the sample configuration's \"- id: 1 \" line has changed";
  yaml = with_id;
  std::ofstream out(config_path_);
  out << yaml;
  ASSERT_TRUE(out.good());
  setenv("CYCLONEDDS_URI", ("file://" + xml_path_).c_str(), 1);
}

void ServiceProcess::TearDown() {
  other_pids_.push_back(pid_);
  for (pid_t pid : other_pids_) {
    if (pid <= 0) continue;
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
  }
  other_pids_.clear();
  pid_ = -1;
  std::remove(xml_path_.c_str());
  std::remove(config_path_.c_str());
}

void ServiceProcess::edit_config(const std::string& pattern, const std::string& replacement) {
  const std::string yaml = read_text_file(config_path_);
  const std::string edited = std::regex_replace(yaml, std::regex(pattern), replacement);
  ASSERT_NE(edited, yaml) << "pattern not found: " << pattern;
  std::ofstream(config_path_) << edited;
}

void ServiceProcess::add_actuator(std::uint32_t id, const std::string& name) {
  const std::string yaml = read_text_file(config_path_);
  const auto list = yaml.find("actuators:\n");
  ASSERT_NE(list, std::string::npos);
  std::string entry = yaml.substr(list + std::string("actuators:\n").size());
  entry = std::regex_replace(entry, std::regex("- id: " + std::to_string(kActuatorId) + " "),
                             "- id: " + std::to_string(id) + " ");
  entry = std::regex_replace(entry, std::regex("name: rig "), "name: " + name + " ");
  std::ofstream(config_path_) << yaml << entry;
}

std::vector<std::string> ServiceProcess::service_command(
    const std::vector<std::string>& extra_args) const {
  std::vector<std::string> args{ISA_SERVICE_EXE, "--config", config_path_};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  return args;
}

void ServiceProcess::start_service(const std::vector<std::string>& extra_args) {
  pid_ = spawn(service_command(extra_args));
  ASSERT_GT(pid_, 0);
}

pid_t ServiceProcess::start_other_service() {
  const pid_t pid = spawn(service_command({}));
  EXPECT_GT(pid, 0);
  other_pids_.push_back(pid);
  return pid;
}

std::optional<int> ServiceProcess::stop_service(int signal) {
  if (kill(pid_, signal) != 0) return std::nullopt;
  const std::optional<int> status = wait_exit(pid_, 20s);
  if (status) pid_ = -1;
  return status;
}

}  // namespace isa::test
