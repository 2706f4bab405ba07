// isa-record against the real isa-service on a private loopback domain: a client claims,
// enables and activates the actuator and steps it 2 mm while isa-record records; then the
// file carries the service's provenance, its gap count matches the report, it shows the
// move, and plot_recording.py finds the step in it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "isa/idl/dds.hpp"
#include "loopback.hpp"
#include "recording_parser.hpp"
#include "temporary_directory.hpp"

extern char** environ;

namespace isa::record {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr std::uint32_t kActuator = 1;  // the sample configuration's actuator "rig"
constexpr std::uint64_t kClientId = 0x5EC0'4D00'0000'0001;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Spawns args (stdout, stderr to the paths if given); the pid, or -1.
pid_t spawn(std::vector<std::string> args, const std::string& stdout_path = {},
            const std::string& stderr_path = {}) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!stdout_path.empty())
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!stderr_path.empty())
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

// Sends `signal` and waits up to 20 s; the wait status, or nullopt.
std::optional<int> stop(pid_t& pid, int signal) {
  kill(pid, signal);
  for (const auto deadline = Clock::now() + 20s; Clock::now() < deadline;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      pid = -1;
      return status;
    }
    std::this_thread::sleep_for(10ms);
  }
  return std::nullopt;
}

// Takes samples until pred holds for one (waitset, no polling); false on timeout.
template <class T, class Pred>
bool wait_for(idl::Reader<T>& reader, const idl::Participant& participant,
              std::chrono::milliseconds timeout, Pred&& pred) {
  idl::WaitSet waitset(participant);
  waitset.attach(
      idl::check(dds_create_readcondition(reader.handle(), DDS_ANY_STATE), "readcondition"), 1);
  bool found = false;
  for (const auto deadline = Clock::now() + timeout; !found && Clock::now() < deadline;) {
    waitset.wait(
        std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()).count());
    while (!found && reader.take() > 0)
      reader.for_each_valid(
          [&](const T& sample, const dds_sample_info_t&) { found = found || pred(sample); });
  }
  return found;
}

class RecordService : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(directory_.path().empty());
    const std::string xml = directory_.path() + "/lo.xml";
    idl::test::write_loopback_config(xml);
    setenv("CYCLONEDDS_URI", ("file://" + xml).c_str(), 1);
    domain_ = 161 + (getpid() + 15) % 30;  // record tests: 161..190
    std::string yaml =
        read_text(std::string(ISA_SOURCE_DIR) + "/service/service_config/isa-service.yaml");
    ASSERT_FALSE(yaml.empty());
    yaml = std::regex_replace(yaml, std::regex("domain_id: 0"),
                              "domain_id: " + std::to_string(domain_));
    yaml = std::regex_replace(yaml, std::regex("priority: 80"), "priority: 0");
    yaml = std::regex_replace(yaml, std::regex("lock_memory: true"), "lock_memory: false");
    yaml = std::regex_replace(yaml, std::regex("plant_parameters: default"),
                              "plant_parameters: " + plant_file_);
    config_ = directory_.path() + "/isa-service.yaml";
    std::ofstream(config_) << yaml;
  }
  void TearDown() override {
    for (pid_t pid : {service_pid_, recorder_pid_}) {
      if (pid > 0) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
    }
  }

  test::TemporaryDirectory directory_;
  const std::string plant_file_ = std::string(ISA_SOURCE_DIR) + "/plant/config/isa-plant.yaml";
  std::string config_;
  dds_domainid_t domain_ = 0;
  pid_t service_pid_ = -1;
  pid_t recorder_pid_ = -1;
};

TEST_F(RecordService, RecordsAStepOfTheRealServiceWithItsProvenance) {
  service_pid_ = spawn({ISA_SERVICE_EXE, "--config", config_});
  ASSERT_GT(service_pid_, 0);
  const std::string recorder_stdout = directory_.path() + "/stdout.txt";
  recorder_pid_ = spawn({ISA_RECORD_EXE, "--domain", std::to_string(domain_), "--output",
                         directory_.path() + "/rec/"},
                        recorder_stdout);
  ASSERT_GT(recorder_pid_, 0);

  idl::Participant participant(domain_);
  idl::Topic<isa_v2_Status> status_topic(participant);
  idl::Topic<isa_v2_Telemetry> telemetry_topic(participant);
  idl::Topic<isa_v2_OwnershipRequest> claim_topic(participant);
  idl::Topic<isa_v2_OwnershipStatus> owner_topic(participant);
  idl::Topic<isa_v2_StateCommand> command_topic(participant);
  idl::Topic<isa_v2_StateCommandResult> result_topic(participant);
  idl::Topic<isa_v2_Setpoint> setpoint_topic(participant);
  idl::Reader<isa_v2_Status> status_reader(participant, status_topic, 8);
  idl::Reader<isa_v2_Telemetry> telemetry_reader(participant, telemetry_topic, 64);
  idl::Reader<isa_v2_OwnershipStatus> owner_reader(participant, owner_topic, 8);
  idl::Reader<isa_v2_StateCommandResult> result_reader(participant, result_topic, 8);
  idl::Writer<isa_v2_OwnershipRequest> claim_writer(participant, claim_topic);
  idl::Writer<isa_v2_StateCommand> command_writer(participant, command_topic);
  idl::Writer<isa_v2_Setpoint> setpoint_writer(participant, setpoint_topic);

  ASSERT_TRUE(wait_for(status_reader, participant, 20s, [](const isa_v2_Status& s) {
    return s.actuator_id == kActuator && s.state == isa_v2_STATE_DISABLED;
  }));
  ASSERT_TRUE(claim_writer.wait_for_readers(1, DDS_SECS(10)));
  ASSERT_TRUE(command_writer.wait_for_readers(1, DDS_SECS(10)));
  ASSERT_TRUE(setpoint_writer.wait_for_readers(1, DDS_SECS(10)));
  ASSERT_TRUE(result_reader.wait_for_writers(1, DDS_SECS(10)));

  std::uint64_t request_id = 0;
  isa_v2_OwnershipRequest claim{};
  claim.actuator_id = kActuator;
  claim.client_id = kClientId;
  claim.request_id = ++request_id;
  claim.action = isa_v2_OWNERSHIP_CLAIM;
  std::snprintf(claim.client_name, sizeof claim.client_name, "record-test");
  ASSERT_GE(claim_writer.write(claim), 0);
  ASSERT_TRUE(wait_for(owner_reader, participant, 10s, [](const isa_v2_OwnershipStatus& o) {
    return o.owner_client_id == kClientId;
  }));
  for (const isa_v2_StateCommandKind kind :
       {isa_v2_STATE_COMMAND_ENABLE, isa_v2_STATE_COMMAND_ACTIVATE}) {
    const std::uint64_t id = ++request_id;
    ASSERT_GE(command_writer.write(isa_v2_StateCommand{kActuator, kClientId, id, kind}), 0);
    ASSERT_TRUE(wait_for(result_reader, participant, 10s, [&](const isa_v2_StateCommandResult& r) {
      if (r.client_id != kClientId || r.request_id != id) return false;
      EXPECT_EQ(r.code, isa_v2_RESULT_ACCEPTED) << r.reason;
      return true;
    }));
  }
  double start_m = NAN;
  ASSERT_TRUE(wait_for(telemetry_reader, participant, 10s, [&](const isa_v2_Telemetry& t) {
    start_m = t.piston_position_m;
    return t.state == isa_v2_STATE_ACTIVE;
  }));

  // Hold the start for 0.3 s, then a 2 mm setpoint step (through the demand source) held for 0.7 s;
  // setpoints at 100 Hz keep the service's setpoint watchdog fed.
  const double target_m = std::round((start_m + 0.002) * 1e6) / 1e6;
  std::uint64_t sequence = 0;
  auto next = Clock::now();
  for (int i = 0; i < 100; ++i) {
    isa_v2_Setpoint setpoint{};
    setpoint.actuator_id = kActuator;
    setpoint.client_id = kClientId;
    setpoint.sequence_number = ++sequence;
    setpoint.position_m = i < 30 ? start_m : target_m;
    setpoint.use_generator = true;
    setpoint_writer.write(setpoint);
    next += 10ms;
    std::this_thread::sleep_until(next);
  }

  const std::optional<int> recorder_exit = stop(recorder_pid_, SIGINT);
  ASSERT_TRUE(recorder_exit.has_value());
  EXPECT_TRUE(WIFEXITED(*recorder_exit) && WEXITSTATUS(*recorder_exit) == 0);
  const std::optional<int> service_exit = stop(service_pid_, SIGTERM);
  ASSERT_TRUE(service_exit.has_value());
  EXPECT_TRUE(WIFEXITED(*service_exit) && WEXITSTATUS(*service_exit) == 0);

  const std::string report = read_text(recorder_stdout);
  std::smatch summary, file_line;
  ASSERT_TRUE(
      std::regex_search(report, summary,
                        std::regex(R"(summary: actuator_id=1 name=rig samples=(\d+) )"
                                   R"(lost=(\d+) gaps=(\d+) restarts=0 silences=0 files=1)")))
      << report;
  ASSERT_TRUE(
      std::regex_search(report, file_line, std::regex(R"(file: actuator_id=1 path=(\S+))")));
  const std::string csv = file_line[1];
  const test::ParsedRecording file = test::parse_recording(csv);
  ASSERT_TRUE(file.problems.empty()) << file.problems.front();
  EXPECT_EQ(file.header.at("actuator_name"), "rig");
  EXPECT_EQ(file.header.at("service_version"), ISA_VERSION);
  EXPECT_EQ(file.header.at("git_revision"), ISA_GIT_REVISION);
  EXPECT_TRUE(std::filesystem::equivalent(file.header.at("plant_parameter_file"), plant_file_));
  EXPECT_EQ(file.header.at("backend"), "simulated");
  EXPECT_NE(file.header.at("smc.lambda_rad_s"), "unknown");
  const test::FileGaps gaps = test::count_file_gaps(file.sequence_numbers);
  EXPECT_EQ(std::stoull(summary[1].str()), file.rows.size());
  EXPECT_EQ(std::stoull(summary[2].str()), gaps.lost);
  EXPECT_EQ(std::stoull(summary[3].str()), gaps.gaps);
  EXPECT_GT(file.rows.size(), 700u);  // at least the 0.7 s the step is held, at 1 kHz

  // The move is in the file: demand at the target, the piston near it (columns 18: demand,
  // 4: piston position).
  ASSERT_FALSE(file.rows.empty());
  bool demand_reached = false, piston_reached = false;
  for (const std::vector<double>& row : file.rows) {
    demand_reached = demand_reached || std::abs(row[18] - target_m) < 1e-9;
    piston_reached = piston_reached || std::abs(row[4] - target_m) < 100e-6;
  }
  const std::vector<double>& last = file.rows.back();
  EXPECT_TRUE(demand_reached) << "target " << target_m << " m; last row: demand " << last[18]
                              << " m, piston " << last[4] << " m, state " << last[30];
  EXPECT_TRUE(piston_reached);

  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (std::system((python + " -c 'import numpy, matplotlib' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "no numpy/matplotlib: plot_recording.py not run";
  const std::string plots = directory_.path() + "/plots";
  const std::string metrics = directory_.path() + "/metrics.txt";
  ASSERT_EQ(std::system((python + " " + ISA_SOURCE_DIR + "/client/record/plot_recording.py " + csv +
                         " --out " + plots + " --step-metrics > " + metrics)
                            .c_str()),
            0);
  const std::string table = read_text(metrics);
  std::printf("%s", table.c_str());
  EXPECT_TRUE(std::regex_search(table, std::regex(R"(\n   1 )"))) << table;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(plots),
                          std::filesystem::directory_iterator()),
            4);
}

}  // namespace
// Issue 10 item 15: the service killed for 2.5 s and started again. isa-record says that the
// source went silent and when it came back, counts the silence and the restart, and counts as
// lost the new run's samples before the first one it received (the service numbers from 1);
// the counts equal what its files show.
TEST_F(RecordService, SaysWhenTheServiceGoesSilentAndCountsWhatARestartLost) {
  service_pid_ = spawn({ISA_SERVICE_EXE, "--config", config_});
  ASSERT_GT(service_pid_, 0);
  const std::string out = directory_.path() + "/stdout.txt";
  const std::string err = directory_.path() + "/stderr.txt";
  recorder_pid_ = spawn({ISA_RECORD_EXE, "--domain", std::to_string(domain_), "--output",
                         directory_.path() + "/rec/"},
                        out, err);
  ASSERT_GT(recorder_pid_, 0);
  idl::Participant participant(domain_);
  idl::Topic<isa_v2_Telemetry> telemetry_topic(participant);
  idl::Reader<isa_v2_Telemetry> telemetry(participant, telemetry_topic, 64);
  ASSERT_TRUE(wait_for(telemetry, participant, 20s, [](const isa_v2_Telemetry&) { return true; }));
  std::this_thread::sleep_for(1500ms);  // recording
  ASSERT_TRUE(stop(service_pid_, SIGKILL).has_value());
  std::this_thread::sleep_for(2500ms);  // silent
  service_pid_ = spawn({ISA_SERVICE_EXE, "--config", config_});
  ASSERT_GT(service_pid_, 0);
  ASSERT_TRUE(wait_for(telemetry, participant, 20s, [](const isa_v2_Telemetry& t) {
    return t.sequence_number < 1000;  // the new run
  }));
  std::this_thread::sleep_for(1500ms);  // recording the new run
  const std::optional<int> status = stop(recorder_pid_, SIGINT);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(WEXITSTATUS(*status), 0);

  const std::string notices = read_text(err);
  EXPECT_TRUE(std::regex_search(
      notices,
      std::regex(R"(isa-record: actuator 1: no telemetry for 1\.\d s: the source is silent)")))
      << notices;
  std::smatch back;
  ASSERT_TRUE(std::regex_search(
      notices, back, std::regex(R"(isa-record: actuator 1: telemetry back after (\d+\.\d) s)")))
      << notices;
  EXPECT_GE(std::stod(back[1].str()), 2.5) << notices;
  const std::string report = read_text(out);
  std::smatch summary;
  ASSERT_TRUE(std::regex_search(report, summary,
                                std::regex(R"(samples=(\d+) lost=(\d+) gaps=(\d+) )"
                                           R"(restarts=1 silences=1 files=(\d+))")))
      << report;
  // The files in the order of their index hold the rows in arrival order.
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory_.path() + "/rec"))
    names.push_back(entry.path().string());
  std::sort(names.begin(), names.end());
  std::uint64_t rows = 0;
  std::vector<std::uint64_t> sequence;
  for (const std::string& name : names) {
    const test::ParsedRecording file = test::parse_recording(name);
    rows += file.rows.size();
    sequence.insert(sequence.end(), file.sequence_numbers.begin(), file.sequence_numbers.end());
  }
  const test::FileGaps gaps = test::count_file_gaps(sequence);
  EXPECT_EQ(std::stoull(summary[1].str()), rows);
  EXPECT_EQ(std::stoull(summary[2].str()), gaps.lost);
  EXPECT_EQ(std::stoull(summary[3].str()), gaps.gaps);
  // The first sample after the restart, and what it says was lost before it.
  const auto restart = std::adjacent_find(sequence.begin(), sequence.end(),
                                          [](std::uint64_t a, std::uint64_t b) { return b < a; });
  ASSERT_NE(restart, sequence.end());
  std::printf(
      "telemetry back after %s s; first sample after the restart: %llu (so %llu lost); summary "
      "lost=%s gaps=%s\n",
      back[1].str().c_str(), static_cast<unsigned long long>(*(restart + 1)),
      static_cast<unsigned long long>(*(restart + 1) - 1), summary[2].str().c_str(),
      summary[3].str().c_str());
  EXPECT_GE(std::stoull(summary[2].str()), *(restart + 1) - 1);
}

}  // namespace isa::record
