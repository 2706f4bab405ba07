// Starts the real isa-service (posix_spawn) on a private loopback domain and drives it over
// DDS with the QoS table: Status, enable, activate, a setpoint 2 mm away, telemetry reaching
// it, SIGTERM and a clean exit. Also --check-config's exit codes.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "isa/idl/dds.hpp"
#include "loopback.hpp"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using namespace isa::idl;

constexpr std::uint32_t kActuatorId = 1;
constexpr std::uint64_t kClientId = 0x1234'5678;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Spawns argv with the current environment; returns the pid (or -1).
pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

// Waits for the child to exit, up to `timeout`; the wait status, or nullopt on timeout.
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

class ServiceProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string base = "/tmp/isa-service-test-" + std::to_string(getpid());
    xml_path_ = base + ".xml";
    config_path_ = base + ".yaml";
    isa::idl::test::write_loopback_config(xml_path_);
    // Domains 201..230: apart from the in-process DDS tests' 1..200.
    domain_ = 201 + getpid() % 30;
    std::string yaml = read_file(std::string(ISA_SOURCE_DIR) + "/service/config/isa-service.yaml");
    ASSERT_FALSE(yaml.empty());
    yaml = std::regex_replace(yaml, std::regex("domain_id: 0"),
                              "domain_id: " + std::to_string(domain_));
    yaml = std::regex_replace(yaml, std::regex("priority: 80"), "priority: 0");
    yaml = std::regex_replace(yaml, std::regex("lock_memory: true"), "lock_memory: false");
    yaml = std::regex_replace(
        yaml, std::regex("plant_parameters: default"),
        "plant_parameters: " + std::string(ISA_SOURCE_DIR) + "/plant/config/isa-plant.yaml");
    {
      std::ofstream out(config_path_);
      out << yaml;
      ASSERT_TRUE(out.good());
    }
    setenv("CYCLONEDDS_URI", ("file://" + xml_path_).c_str(), 1);
  }

  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      pid_ = -1;
    }
    std::remove(xml_path_.c_str());
    std::remove(config_path_.c_str());
  }

  void start_service() {
    pid_ = spawn({ISA_SERVICE_EXE, "--config", config_path_});
    ASSERT_GT(pid_, 0);
  }

  // Waits (waitset) for one sample on `reader` that satisfies pred; false on timeout.
  template <class T, class Pred>
  bool wait_for(Reader<T>& reader, const Participant& participant,
                std::chrono::milliseconds timeout, Pred&& pred) {
    WaitSet waitset(participant);
    const dds_entity_t condition =
        check(dds_create_readcondition(reader.handle(), DDS_ANY_STATE), "readcondition");
    waitset.attach(condition, 1);
    const auto deadline = Clock::now() + timeout;
    bool found = false;
    while (!found && Clock::now() < deadline) {
      const auto left =
          std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
      waitset.wait(left.count());
      while (!found && reader.take() > 0) {
        reader.for_each_valid([&](const T& sample, const dds_sample_info_t&) {
          if (!found && pred(sample)) found = true;
        });
      }
    }
    dds_delete(condition);
    return found;
  }

  std::string xml_path_, config_path_;
  int domain_ = 0;
  pid_t pid_ = -1;
};

TEST_F(ServiceProcess, CheckConfigExitCodes) {
  pid_ = spawn({ISA_SERVICE_EXE, "--check-config", "--config", config_path_});
  ASSERT_GT(pid_, 0);
  std::optional<int> status = wait_exit(pid_, 20s);
  ASSERT_TRUE(status.has_value());
  pid_ = -1;
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 0);

  const std::string bad = config_path_ + ".bad.yaml";
  {
    std::string yaml = read_file(config_path_);
    yaml = std::regex_replace(yaml, std::regex("eta_m_s3: 500.0"), "eta_m_s3: -1.0");
    std::ofstream(bad) << yaml;
  }
  pid_ = spawn({ISA_SERVICE_EXE, "--check-config", "--config", bad});
  ASSERT_GT(pid_, 0);
  status = wait_exit(pid_, 20s);
  std::remove(bad.c_str());
  ASSERT_TRUE(status.has_value());
  pid_ = -1;
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 2);
}

TEST_F(ServiceProcess, EnableActivateTrackSetpointAndStop) {
  start_service();
  Participant participant(domain_);
  Topic<isa_v1_Status> status_topic(participant);
  Topic<isa_v1_Telemetry> telemetry_topic(participant);
  Topic<isa_v1_StateCommand> command_topic(participant);
  Topic<isa_v1_StateCommandResult> result_topic(participant);
  Topic<isa_v1_Setpoint> setpoint_topic(participant);
  Reader<isa_v1_Status> status_reader(participant, status_topic, 8);
  Reader<isa_v1_Telemetry> telemetry_reader(participant, telemetry_topic, 64);
  Reader<isa_v1_StateCommandResult> result_reader(participant, result_topic, 8);
  Writer<isa_v1_StateCommand> command_writer(participant, command_topic);
  Writer<isa_v1_Setpoint> setpoint_writer(participant, setpoint_topic);

  ASSERT_TRUE(wait_for(status_reader, participant, 20s, [](const isa_v1_Status& s) {
    return s.actuator_id == kActuatorId && s.state == isa_v1_STATE_DISABLED;
  })) << "no DISABLED Status from isa-service";
  ASSERT_TRUE(command_writer.wait_for_readers(1, DDS_SECS(10)));
  ASSERT_TRUE(setpoint_writer.wait_for_readers(1, DDS_SECS(10)));
  ASSERT_TRUE(result_reader.wait_for_writers(1, DDS_SECS(10)));

  auto command = [&](std::uint64_t request, isa_v1_StateCommandKind kind,
                     isa_v1_ActuatorState after, std::uint32_t actuator = kActuatorId,
                     isa_v1_ResultCode code = isa_v1_RESULT_ACCEPTED) {
    isa_v1_StateCommand cmd{actuator, kClientId, request, kind};
    ASSERT_GE(command_writer.write(cmd), 0);
    EXPECT_TRUE(wait_for(result_reader, participant, 10s,
                         [&](const isa_v1_StateCommandResult& r) {
                           if (r.request_id != request) return false;
                           EXPECT_EQ(r.code, code) << r.reason;
                           EXPECT_EQ(r.state_after, after) << r.reason;
                           return true;
                         }))
        << "no result for request " << request;
  };
  command(1, isa_v1_STATE_COMMAND_ACTIVATE, isa_v1_STATE_DISABLED, kActuatorId,
          isa_v1_RESULT_REJECTED_STATE);  // enable first
  command(2, isa_v1_STATE_COMMAND_ENABLE, isa_v1_STATE_INIT, 999,
          isa_v1_RESULT_REJECTED_UNKNOWN_ACTUATOR);
  command(3, isa_v1_STATE_COMMAND_ENABLE, isa_v1_STATE_HOLD);
  command(4, isa_v1_STATE_COMMAND_ACTIVATE, isa_v1_STATE_ACTIVE);

  double start_m = NAN;
  ASSERT_TRUE(wait_for(telemetry_reader, participant, 10s, [&](const isa_v1_Telemetry& t) {
    if (t.actuator_id != kActuatorId || t.state != isa_v1_STATE_ACTIVE) return false;
    start_m = t.piston_position_m;
    return true;
  }));
  const double target_m = start_m + 0.002;
  // The SMC's boundary layer with friction leaves a steady error of some tens of um (seen:
  // up to 53 um); the demand itself must end on the target.
  constexpr double kTolerance_m = 100e-6;
  constexpr double kDemandTolerance_m = 1e-6;

  // Setpoints are a best-effort stream: keep sending the target while watching telemetry.
  std::uint64_t sequence = 0;
  auto send_setpoint = [&](double position_m) {
    isa_v1_Setpoint sp{};
    sp.actuator_id = kActuatorId;
    sp.client_id = kClientId;
    sp.sequence_number = ++sequence;
    sp.position_m = position_m;
    sp.use_generator = true;
    setpoint_writer.write(sp);
  };
  send_setpoint(NAN);  // rejected by the service, must not move anything
  int settled = 0;
  double last_m = start_m;
  double last_demand_m = NAN;
  const auto deadline = Clock::now() + 10s;
  while (settled < 50 && Clock::now() < deadline) {
    send_setpoint(target_m);
    wait_for(telemetry_reader, participant, 20ms, [&](const isa_v1_Telemetry& t) {
      if (t.actuator_id != kActuatorId) return false;
      last_m = t.piston_position_m;
      last_demand_m = t.demand_position_m;
      const bool there = std::abs(last_m - target_m) < kTolerance_m &&
                         std::abs(t.demand_position_m - target_m) < kDemandTolerance_m;
      settled = there ? settled + 1 : 0;
      return settled >= 50;
    });
  }
  EXPECT_GE(settled, 50) << "piston at " << last_m << " m, demand " << last_demand_m
                         << " m, target " << target_m << " m";

  // HOLD: ACTIVE -> STOPPING, and once the demand is at rest, STOPPING -> HOLD (Status).
  command(5, isa_v1_STATE_COMMAND_HOLD, isa_v1_STATE_STOPPING);
  EXPECT_TRUE(wait_for(status_reader, participant, 10s, [](const isa_v1_Status& s) {
    return s.actuator_id == kActuatorId && s.state == isa_v1_STATE_HOLD &&
           s.previous_state == isa_v1_STATE_STOPPING;
  })) << "no STOPPING -> HOLD";

  ASSERT_EQ(kill(pid_, SIGTERM), 0);
  const std::optional<int> status = wait_exit(pid_, 20s);
  ASSERT_TRUE(status.has_value()) << "isa-service did not exit after SIGTERM";
  pid_ = -1;
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 0);
}

}  // namespace
