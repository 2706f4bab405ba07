// End to end: the real isa-service (spawned with a generated configuration on a private
// loopback domain, 131..160) driven through the client library and the real isactl binary.
// Every process a test starts is killed in TearDown.
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <regex>
#include <thread>

#include "fake_service.hpp"
#include "isa/client/client.hpp"
#include "isa/client/setpoint_stream.hpp"
#include "isa/client/telemetry_subscription.hpp"
#include "isa/client/text.hpp"
#include "loopback.hpp"
#include "process.hpp"

namespace {

using namespace std::chrono_literals;
using namespace isa::client::test;
using Clock = std::chrono::steady_clock;

// The SMC with friction leaves a steady error of some tens of um (service_process_test).
constexpr double kPositionTolerance_m = 100e-6;

class EndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = "/tmp/isa-client-test-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    isa::idl::test::write_loopback_config(base_ + ".xml");
    setenv("CYCLONEDDS_URI", ("file://" + base_ + ".xml").c_str(), 1);
    domain_ = 131 + getpid() % 30;
    // An actuator id of this process too: parallel tests that land on one domain stay apart.
    actuator_ = 1000 + static_cast<std::uint32_t>(getpid()) % 100000;
    write_config(base_ + ".yaml", actuator_);
  }

  // The sample configuration on our domain, hosting `actuator_id`, without real-time
  // privileges.
  void write_config(const std::string& path, std::uint32_t actuator_id) {
    std::string yaml =
        read_text(std::string(ISA_SOURCE_DIR) + "/service/service_config/isa-service.yaml");
    ASSERT_FALSE(yaml.empty());
    yaml = std::regex_replace(yaml, std::regex("domain_id: 0"),
                              "domain_id: " + std::to_string(domain_));
    yaml = std::regex_replace(yaml, std::regex("- id: 1 "),
                              "- id: " + std::to_string(actuator_id) + " ");
    yaml = std::regex_replace(yaml, std::regex("priority: 80"), "priority: 0");
    yaml = std::regex_replace(yaml, std::regex("lock_memory: true"), "lock_memory: false");
    yaml = std::regex_replace(
        yaml, std::regex("plant_parameters: default"),
        "plant_parameters: " + std::string(ISA_SOURCE_DIR) + "/plant/config/isa-plant.yaml");
    std::ofstream(path) << yaml;
  }

  void TearDown() override {
    for (pid_t pid : children_) kill_and_reap(pid);
    for (const char* suffix : {".xml", ".yaml", ".yaml.out", ".yaml.err", "-2.yaml", "-2.yaml.out",
                               "-2.yaml.err", ".out", ".err"})
      std::remove((base_ + suffix).c_str());
  }

  void start_service(const std::string& config_suffix = ".yaml") {
    children_.push_back(spawn({ISA_SERVICE_EXE, "--config", base_ + config_suffix},
                              base_ + config_suffix + ".out", base_ + config_suffix + ".err"));
  }

  pid_t start_isactl(std::vector<std::string> args) {
    args.insert(args.begin(), {ISACTL_EXE, "--domain", std::to_string(domain_)});
    const pid_t pid = spawn(args, base_ + ".out", base_ + ".err");
    children_.push_back(pid);
    return pid;
  }

  // Runs isactl to its end (killed after `timeout`).
  Completed isactl(std::vector<std::string> args, std::chrono::milliseconds timeout = 30s) {
    const pid_t pid = start_isactl(std::move(args));
    Completed done;
    if (const std::optional<int> status = wait_exit(pid, timeout)) {
      std::erase(children_, pid);
      if (WIFEXITED(*status)) done.exit_code = WEXITSTATUS(*status);
    }
    done.out = read_text(base_ + ".out");
    done.err = read_text(base_ + ".err");
    return done;
  }

  std::string id() const { return std::to_string(actuator_); }

  std::string base_;
  dds_domainid_t domain_ = 0;
  std::uint32_t actuator_ = 0;
  std::vector<pid_t> children_;
};

// Latest telemetry sample of the actuator (waits for one).
std::optional<isa_v2_Telemetry> latest_telemetry(isa::client::TelemetrySubscription& telemetry) {
  std::optional<isa_v2_Telemetry> latest;
  const auto deadline = Clock::now() + 5s;
  while (!latest && Clock::now() < deadline) {
    telemetry.wait(100ms);
    for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take())
      latest = batch.back();
  }
  return latest;
}

// Whether 50 consecutive samples sit within tolerance of the target, within `timeout`.
bool settles_at(isa::client::TelemetrySubscription& telemetry, double target_m,
                std::chrono::milliseconds timeout, double& last_m) {
  int inside = 0;
  const auto deadline = Clock::now() + timeout;
  while (inside < 50 && Clock::now() < deadline) {
    telemetry.wait(100ms);
    for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take()) {
      for (const isa_v2_Telemetry& t : batch) {
        last_m = t.piston_position_m;
        inside = std::abs(last_m - target_m) < kPositionTolerance_m ? inside + 1 : 0;
      }
    }
  }
  return inside >= 50;
}

TEST_F(EndToEnd, ListAndStatus) {
  start_service();
  const Completed list = isactl({"--timeout-s", "20", "--json", "list"});
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("\"actuator_id\":" + id()), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("\"name\":\"rig\""), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("\"owner\":\"nobody\""), std::string::npos) << list.out;

  const Completed status = isactl({"--actuator", id(), "status"});
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("actuator " + id() + " (rig), simulated backend"), std::string::npos)
      << status.out;
  EXPECT_TRUE(std::regex_search(status.out, std::regex("state +disabled"))) << status.out;
}

TEST_F(EndToEnd, UnknownActuatorExitCodeAndMessage) {
  start_service();
  isa::client::Client observer(domain_);
  ASSERT_TRUE(observer.wait_for_status(actuator_, 20s).has_value());
  const std::string unknown = std::to_string(actuator_ + 1);
  const Completed r = isactl({"--actuator", unknown, "--timeout-s", "1", "status"});
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.err.find("actuator_id = " + unknown + " was not seen on the domain"),
            std::string::npos)
      << r.err;
}

TEST_F(EndToEnd, NoServiceTimesOut) {
  const Completed r = isactl({"--timeout-s", "0.5", "list"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("no actuator on domain"), std::string::npos) << r.err;
}

TEST_F(EndToEnd, UsageErrorsNameTheFlag) {
  const Completed r = isactl({"--actuator", id(), "move", "--to-mm", "nan"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--to-mm = \"nan\""), std::string::npos) << r.err;
  EXPECT_EQ(isactl({"move"}).exit_code, 2);  // --to-mm is required
}

// Issue 10 item 14: each state command's help says its transition; every command's help shows
// the global flags, which may come after the command.
TEST_F(EndToEnd, CommandHelpShowsTransitionAndGlobalFlags) {
  const Completed enable = isactl({"enable", "--help"});
  EXPECT_EQ(enable.exit_code, 0) << enable.err;
  EXPECT_NE(enable.out.find("DISABLED -> HOLD"), std::string::npos) << enable.out;
  EXPECT_NE(enable.out.find("Global flags (before or after the command)"), std::string::npos)
      << enable.out;
  const Completed quick_stop = isactl({"quick-stop", "--help"});
  EXPECT_NE(quick_stop.out.find("ACTIVE -> STOPPING (fastest deceleration) -> HOLD"),
            std::string::npos)
      << quick_stop.out;
  EXPECT_NE(isactl({"reset", "--help"}).out.find("FAULT -> DISABLED"), std::string::npos);
}

TEST_F(EndToEnd, StateCommandsThroughIsactlInOneRun) {
  start_service();
  isa::client::Client observer(domain_);
  ASSERT_TRUE(observer.wait_for_status(actuator_, 20s).has_value());
  // ACTIVATE from DISABLED is a state error: exit 3 with the service's code.
  const Completed wrong = isactl({"--actuator", id(), "run", "claim", "activate"});
  EXPECT_EQ(wrong.exit_code, 3) << wrong.err;
  EXPECT_NE(wrong.err.find("rejected_state"), std::string::npos) << wrong.err;

  const Completed r =
      isactl({"--actuator", id(), "--json", "run", "claim", "enable", "activate", "hold"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"state_before\":\"disabled\",\"state_after\":\"hold\""), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\"state_before\":\"hold\",\"state_after\":\"active\""), std::string::npos)
      << r.out;
}

TEST_F(EndToEnd, TuneThroughIsactl) {
  start_service();
  // lambda 400 Hz is beyond the allowed 150 Hz: isactl refuses it from the shared range
  // table, in Hz as typed, before sending (issue 10 item 14).
  const Completed bad =
      isactl({"--actuator", id(), "--timeout-s", "20", "--claim", "tune", "--lambda-hz", "400"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--lambda-hz = 400 is outside [0.000159155, 150] Hz"), std::string::npos)
      << bad.err;
  // NaN is no "not given" marker (item 10): refused, nothing changed.
  const Completed nan =
      isactl({"--actuator", id(), "--claim", "tune", "--lambda-hz", "nan", "--eta-m-s3", "400"});
  EXPECT_EQ(nan.exit_code, 2) << nan.err;
  EXPECT_NE(nan.err.find("--lambda-hz = \"nan\" is not a finite number"), std::string::npos)
      << nan.err;

  const Completed good = isactl({"--actuator", id(), "--claim", "tune", "--lambda-hz", "40"});
  EXPECT_EQ(good.exit_code, 0) << good.err;
  isa::client::Client observer(domain_);
  const auto deadline = Clock::now() + 10s;
  double lambda_rad_s = 0.0;
  while (std::abs(lambda_rad_s - 2.0 * std::numbers::pi * 40.0) > 1e-9 && Clock::now() < deadline) {
    if (auto status = observer.wait_for_status(actuator_, 1s))
      lambda_rad_s = status->smc.lambda_rad_s;
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_NEAR(lambda_rad_s, 2.0 * std::numbers::pi * 40.0, 1e-9);
}

TEST_F(EndToEnd, WatchPrintsTelemetryLines) {
  start_service();
  const Completed r =
      isactl({"--actuator", id(), "--timeout-s", "20", "--json", "watch", "--duration-s", "0.5"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"actuator_id\":" + id() + ","), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"state\":\"disabled\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"piston_position_m\":"), std::string::npos) << r.out;
}

TEST_F(EndToEnd, CommandsWithoutAClaimAreRejected) {
  start_service();
  const Completed r = isactl({"--actuator", id(), "--timeout-s", "20", "enable"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("rejected_not_owner"), std::string::npos) << r.err;
}

TEST_F(EndToEnd, LibraryClaimEnableActivateMoveReachesTarget) {
  start_service();
  isa::client::Client client(domain_, "end-to-end");
  isa::client::TelemetrySubscription telemetry(client, {actuator_});
  ASSERT_TRUE(client.wait_for_status(actuator_, 20s).has_value());
  const isa::client::OwnershipResult claimed = client.claim(actuator_, 10s);
  ASSERT_EQ(claimed.code, isa_v2_RESULT_ACCEPTED) << claimed.reason;
  EXPECT_EQ(claimed.owner_client_id, client.client_id());
  ASSERT_EQ(client.command(actuator_, isa_v2_STATE_COMMAND_ENABLE, 10s).state_after,
            isa_v2_STATE_HOLD);
  ASSERT_EQ(client.command(actuator_, isa_v2_STATE_COMMAND_ACTIVATE, 10s).state_after,
            isa_v2_STATE_ACTIVE);
  const std::optional<isa_v2_Telemetry> start = latest_telemetry(telemetry);
  ASSERT_TRUE(start.has_value());
  const double target_m = start->piston_position_m + 0.004;
  const isa::client::MotionResult moved =
      client.run_motion(actuator_, isa::client::move_to(target_m), 10s, 10s);
  ASSERT_EQ(moved.code, isa_v2_RESULT_COMPLETED) << moved.reason;
  double last_m = NAN;
  EXPECT_TRUE(settles_at(telemetry, target_m, 5s, last_m))
      << "piston at " << last_m << " m, target " << target_m << " m";
}

TEST_F(EndToEnd, SetpointStreamIsFollowed) {
  start_service();
  isa::client::Client client(domain_, "setpoints");
  isa::client::TelemetrySubscription telemetry(client, {actuator_});
  isa::client::SetpointStream setpoints(client, actuator_);
  ASSERT_TRUE(client.wait_for_status(actuator_, 20s).has_value());
  ASSERT_EQ(client.claim(actuator_, 10s).code, isa_v2_RESULT_ACCEPTED);
  ASSERT_EQ(client.command(actuator_, isa_v2_STATE_COMMAND_ENABLE, 10s).code,
            isa_v2_RESULT_ACCEPTED);
  ASSERT_EQ(client.command(actuator_, isa_v2_STATE_COMMAND_ACTIVATE, 10s).code,
            isa_v2_RESULT_ACCEPTED);
  ASSERT_TRUE(setpoints.wait_for_service(10s));
  const std::optional<isa_v2_Telemetry> start = latest_telemetry(telemetry);
  ASSERT_TRUE(start.has_value());
  const double target_m = start->piston_position_m - 0.003;
  // A stream must keep coming (the service's setpoint watchdog): one every 10 ms while
  // watching the telemetry.
  int inside = 0;
  double last_m = NAN;
  const auto deadline = Clock::now() + 10s;
  while (inside < 50 && Clock::now() < deadline) {
    ASSERT_GE(setpoints.send(target_m), 0);
    telemetry.wait(10ms);
    for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take()) {
      for (const isa_v2_Telemetry& t : batch) {
        last_m = t.piston_position_m;
        inside = std::abs(last_m - target_m) < kPositionTolerance_m ? inside + 1 : 0;
      }
    }
  }
  EXPECT_GE(inside, 50) << "piston at " << last_m << " m, target " << target_m << " m";
  EXPECT_GT(setpoints.last_sequence_number(), 0u);
}

TEST_F(EndToEnd, IsactlMovePrintsStepMetrics) {
  start_service();
  const Completed r = isactl({"--actuator", id(), "--timeout-s", "20", "--json", "run", "claim",
                              "enable", "activate", "move --to-mm 50", "step --to-mm 54"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  // The step's own JSON line: its step metrics.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      r.out, m,
      std::regex("\"command\":\"step\".*\"target_m\":([-0-9.e]+),\"rise_time_s\":([-0-9.e]+)"
                 ".*\"final_error_m\":([-0-9.e]+),\"settled\":(true|false)")))
      << r.out;
  EXPECT_NEAR(std::stod(m[1]), 0.054, 1e-12);
  const double rise_s = std::stod(m[2]);
  EXPECT_GT(rise_s, 0.0);
  EXPECT_LT(rise_s, 0.2);  // a 4 mm step with the SMC: tens of ms (README); not a timing test
  EXPECT_LT(std::abs(std::stod(m[3])), kPositionTolerance_m);
  EXPECT_EQ(m[4], "true");
}

TEST_F(EndToEnd, IsactlSweepPrintsItsFrequencyResponse) {
  start_service();
  const Completed r = isactl(
      {"--actuator", id(), "--timeout-s", "20", "--json", "run", "claim", "enable", "activate",
       "sweep --centre-mm 50 --amplitude-mm 0.5 --from-hz 5 --to-hz 40 --points 4"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.out, m, std::regex("\"command\":\"sweep\".*\"sweep\":\\[(.*)\\]")))
      << r.out;
  const std::string points = m[1];
  const std::regex point("\"frequency_hz\"");
  const std::ptrdiff_t count = std::distance(
      std::sregex_iterator(points.begin(), points.end(), point), std::sregex_iterator());
  EXPECT_EQ(count, 4) << points;
  // At 5 Hz the loop (bandwidth tens of Hz) follows: gain about 1, little lag.
  ASSERT_TRUE(std::regex_search(points, m, std::regex("\"gain\":([-0-9.e]+)"))) << points;
  EXPECT_NEAR(std::stod(m[1]), 1.0, 0.1) << points;
  EXPECT_NE(r.out.find("\"bandwidth_hz\":"), std::string::npos) << r.out;
}

TEST_F(EndToEnd, TwoServicesOnOneDomain) {
  // Each hosts its own actuator; both answer every request, the other one with
  // REJECTED_UNKNOWN_ACTUATOR, which the client must not take for the answer.
  const std::uint32_t second = actuator_ + 1;
  write_config(base_ + "-2.yaml", second);
  start_service();
  start_service("-2.yaml");
  isa::client::Client client(domain_, "two-services");
  const std::vector<isa::client::ActuatorInfo> seen = client.discover(20s, 1s);
  ASSERT_GE(seen.size(), 2u);
  for (const std::uint32_t id : {actuator_, second}) {
    ASSERT_EQ(client.claim(id, 10s).code, isa_v2_RESULT_ACCEPTED) << id;
    const isa::client::StateCommandResult r = client.command(id, isa_v2_STATE_COMMAND_ENABLE, 10s);
    EXPECT_EQ(r.code, isa_v2_RESULT_ACCEPTED) << id << ": " << r.reason;
    EXPECT_EQ(r.state_after, isa_v2_STATE_HOLD) << id;
  }
}

TEST_F(EndToEnd, SecondClientIsRejected) {
  start_service();
  isa::client::Client owner(domain_, "the-owner");
  isa::client::Client other(domain_, "the-other");
  ASSERT_TRUE(owner.wait_for_status(actuator_, 20s).has_value());
  ASSERT_EQ(owner.claim(actuator_, 10s).code, isa_v2_RESULT_ACCEPTED);
  const isa::client::OwnershipResult refused = other.claim(actuator_, 10s);
  EXPECT_EQ(refused.code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_NE(refused.reason.find("the-owner"), std::string::npos) << refused.reason;
  const isa::client::StateCommandResult enable =
      other.command(actuator_, isa_v2_STATE_COMMAND_ENABLE, 10s);
  EXPECT_EQ(enable.code, isa_v2_RESULT_REJECTED_NOT_OWNER) << enable.reason;
  EXPECT_EQ(enable.state_after, isa_v2_STATE_DISABLED);
  EXPECT_EQ(owner.command(actuator_, isa_v2_STATE_COMMAND_ENABLE, 10s).code,
            isa_v2_RESULT_ACCEPTED);
}

TEST_F(EndToEnd, KilledOwnersLeaseFreesTheActuator) {
  start_service();
  isa::client::Client observer(domain_, "observer");
  ASSERT_TRUE(observer.wait_for_status(actuator_, 20s).has_value());
  // An isactl that claims and then holds the claim while it watches.
  const pid_t owner = start_isactl(
      {"--actuator", id(), "--timeout-s", "20", "run", "claim", "watch --duration-s 60"});
  auto owner_id = [&] {
    const std::optional<isa_v2_OwnershipStatus> s = observer.ownership(actuator_);
    return s ? s->owner_client_id : 0;
  };
  const auto claim_deadline = Clock::now() + 20s;
  while (owner_id() == 0 && Clock::now() < claim_deadline) std::this_thread::sleep_for(20ms);
  ASSERT_NE(owner_id(), 0u) << read_text(base_ + ".err");
  EXPECT_EQ(observer.claim(actuator_, 10s).code, isa_v2_RESULT_REJECTED_NOT_OWNER);

  ASSERT_EQ(kill(owner, SIGKILL), 0);
  const auto killed = Clock::now();
  while (owner_id() != 0 && Clock::now() < killed + 10s) std::this_thread::sleep_for(20ms);
  const double freed_s = std::chrono::duration<double>(Clock::now() - killed).count();
  EXPECT_EQ(owner_id(), 0u) << "still owned " << freed_s << " s after SIGKILL";
  std::printf("lease freed the actuator %.2f s after SIGKILL of its owner\n", freed_s);
  EXPECT_EQ(observer.claim(actuator_, 10s).code, isa_v2_RESULT_ACCEPTED);
}

// Issue 10 item 8: a step into a following-error fault (6 -> 94 mm) is a failure: exit 6, the
// fault and its reason, no step metrics (before: "step: completed", "rise nan ms", exit 0).
TEST_F(EndToEnd, AStepThatEndsInAFaultFails) {
  start_service();
  const Completed r = isactl({"--actuator", id(), "--timeout-s", "20", "run", "claim", "enable",
                              "activate", "move --to-mm 6", "step --to-mm 94"});
  EXPECT_EQ(r.exit_code, 6) << r.err << r.out;
  EXPECT_NE(r.err.find("step: the actuator went to FAULT: following_error"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("following error"), std::string::npos) << r.err;  // the service's reason
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("step: completed"), std::string::npos) << r.out;
  // Item 16: watch shows the latched fault once its cause has gone, with a short duration.
  const Completed w = isactl({"--actuator", id(), "watch", "--duration-s", "0.2"});
  EXPECT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.out.find(" fault "), std::string::npos) << w.out;
  EXPECT_NE(w.out.find("latched following_error"), std::string::npos) << w.out;
}

// Issue 10 item 12: a move waits for its own expected duration plus --timeout-s (10 mm at
// 5 mm/s: 2 s, with --timeout-s 1; before: exit 4 after 1 s).
TEST_F(EndToEnd, AMoveWaitsForItsOwnDuration) {
  start_service();
  isa::client::Client observer(domain_);
  ASSERT_TRUE(observer.wait_for_status(actuator_, 20s).has_value());
  const Completed r =
      isactl({"--actuator", id(), "--timeout-s", "1", "run", "claim", "enable", "activate",
              "move --to-mm 40", "move --to-mm 50 --max-velocity-mm-s 5"});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("step 40."), std::string::npos) << r.out;
}

// Issue 10 items 13/14: global flags after the command; one prefix per message; an unknown
// actuator in watch exits 5; ids beyond the service's range refused.
TEST_F(EndToEnd, GlobalFlagsAfterTheCommandAndPlainMessages) {
  start_service();
  const Completed status = isactl({"status", "--actuator", id(), "--timeout-s", "20"});
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("actuator " + id() + " (rig)"), std::string::npos) << status.out;

  const Completed missing = isactl({"status"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "isactl: status: --actuator <id> is required by status\n");

  const Completed unknown =
      isactl({"--actuator", std::to_string(actuator_ + 1), "--timeout-s", "1", "watch"});
  EXPECT_EQ(unknown.exit_code, 5) << unknown.err << unknown.out;
  EXPECT_EQ(unknown.out, "");

  const Completed beyond = isactl({"--actuator", "2147483648", "status"});
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_NE(beyond.err.find("--actuator = 2147483648 is outside [1, 2147483647]"),
            std::string::npos)
      << beyond.err;

  const Completed typo = isactl({"--actuator", id(), "run", "claim", "stpe --to-mm 3"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("unknown command \"stpe\""), std::string::npos) << typo.err;
}

// Issue 10 item 1 (client side): two services hosting one id: `isactl list` says so.
TEST_F(EndToEnd, ListShowsTwoServicesHostingOneId) {
  std::ofstream(base_ + "-2.yaml") << read_text(base_ + ".yaml");
  start_service();
  start_service("-2.yaml");
  isa::client::Client observer(domain_);
  ASSERT_TRUE(observer.wait_for_status(actuator_, 20s).has_value());
  std::this_thread::sleep_for(1s);  // both services up
  const Completed r = isactl({"--timeout-s", "20", "list"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("CONFLICT: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pid "), std::string::npos) << r.out;
}

// Issue 10 item 22 (client side): `isactl stop-all` and `isactl --actuator N estop` over
// isa/v2/all_stop, no claim, each answer printed; against the fake service (tests/client),
// which answers for two actuators and rejects the second's single estop.
TEST_F(EndToEnd, IsactlStopAllAndEstopPrintEveryAnswer) {
  const std::uint32_t second = actuator_ + 1;
  isa::client::test::FakeService service(
      domain_, nullptr, nullptr, nullptr, [&](const isa_v2_AllStop& stop) {
        std::vector<isa_v2_AllStopResult> answers;
        for (const std::uint32_t id : {actuator_, second}) {
          if (stop.actuator_id != isa_v2_ALL_ACTUATORS && stop.actuator_id != id) continue;
          isa_v2_AllStopResult r{};
          r.actuator_id = id;
          r.client_id = stop.client_id;
          r.request_id = stop.request_id;
          const bool refuse = stop.actuator_id == second;
          r.code = refuse ? isa_v2_RESULT_REJECTED_STATE : isa_v2_RESULT_ACCEPTED;
          r.state_before = isa_v2_STATE_ACTIVE;
          r.state_after = refuse ? isa_v2_STATE_ACTIVE : isa_v2_STATE_STOPPING;
          if (refuse) std::snprintf(r.reason, sizeof r.reason, "refused by the fake");
          answers.push_back(r);
        }
        return answers;
      });
  service.publish_status(actuator_);
  service.publish_status(second);
  const Completed all = isactl({"--timeout-s", "10", "stop-all"});
  EXPECT_EQ(all.exit_code, 0) << all.err;
  EXPECT_NE(all.out.find("stop-all: actuator " + id() + " active -> stopping"), std::string::npos)
      << all.out;
  EXPECT_NE(all.out.find("stop-all: actuator " + std::to_string(second) + " active -> stopping"),
            std::string::npos)
      << all.out;
  const Completed one = isactl({"--actuator", std::to_string(second), "--json", "estop"});
  EXPECT_EQ(one.exit_code, 3) << one.err;
  EXPECT_NE(one.out.find("\"command\":\"estop\",\"actuator_id\":" + std::to_string(second) +
                         ",\"code\":\"rejected_state\",\"reason\":\"refused by the fake\""),
            std::string::npos)
      << one.out;
  EXPECT_EQ(isactl({"estop"}).exit_code, 2);  // estop needs --actuator
}

// Docs (issue 10): the owner of a fast sine over most of the stroke (10..90 mm, 0.5 Hz: up to
// 126 mm/s, slow enough that a loaded host's late loop does not trip the 5 mm following-error
// limit) is SIGKILLed at a seeded moment; when its lease runs out the service stops the
// motion (STOPPING at the configured 2 m/s^2, then HOLD). Measured and printed: the time from
// the kill to STOPPING; asserted: the piston never leaves the soft limits (5..95 mm in the
// sample configuration) on the way.
TEST_F(EndToEnd, AKilledOwnersSineStopsInsideTheSoftLimits) {
  constexpr double kSoftMin_m = 0.005, kSoftMax_m = 0.095;
  start_service();
  isa::client::Client observer(domain_, "observer");
  isa::client::TelemetrySubscription telemetry(observer, {actuator_});
  ASSERT_TRUE(observer.wait_for_status(actuator_, 20s).has_value());
  const pid_t owner =
      start_isactl({"--actuator", id(), "--timeout-s", "20", "run", "claim", "enable", "activate",
                    "move --to-mm 50", "sine --centre-mm 50 --amplitude-mm 40 --frequency-hz 0.5"});
  // Wait until the sine runs (the demand leaves 50 mm by more than 10 mm), then a seeded delay.
  const unsigned seed = 20261218u + static_cast<unsigned>(actuator_);
  const auto delay = std::chrono::milliseconds(std::mt19937(seed)() % 1400);
  const auto sine_deadline = Clock::now() + 20s;
  bool running = false;
  while (!running && Clock::now() < sine_deadline) {
    telemetry.wait(50ms);
    for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take())
      for (const isa_v2_Telemetry& t : batch)
        running = running || std::abs(t.demand_position_m - 0.050) > 0.010;
  }
  ASSERT_TRUE(running) << read_text(base_ + ".err");
  std::this_thread::sleep_for(delay);
  ASSERT_EQ(kill(owner, SIGKILL), 0);
  const auto killed = Clock::now();
  std::optional<double> stopping_s;
  bool hold = false;
  std::uint32_t faults = 0;  // a FAULT instead of the lease's stop: which
  double min_m = 1.0, max_m = 0.0;
  while (!hold && Clock::now() < killed + 10s) {
    telemetry.wait(20ms);
    for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take()) {
      for (const isa_v2_Telemetry& t : batch) {
        if (t.state == isa_v2_STATE_FAULT) faults |= t.active_faults | 0x80000000u;
        min_m = std::min(min_m, t.piston_position_m);
        max_m = std::max(max_m, t.piston_position_m);
        if (t.state == isa_v2_STATE_STOPPING && !stopping_s)
          stopping_s = std::chrono::duration<double>(Clock::now() - killed).count();
        hold = hold || (stopping_s && t.state == isa_v2_STATE_HOLD);
      }
    }
  }
  ASSERT_TRUE(stopping_s.has_value())
      << "seed " << seed << (faults ? ": the actuator went to FAULT, " : "")
      << (faults ? isa::client::fault_text(faults & 0x7fffffffu) : "");
  EXPECT_TRUE(hold) << "seed " << seed;
  std::printf(
      "seed %u: kill %lld ms into the sine; STOPPING %.2f s after SIGKILL; piston %.2f..%.2f mm\n",
      seed, static_cast<long long>(delay.count()), *stopping_s, min_m * 1e3, max_m * 1e3);
  EXPECT_GE(min_m, kSoftMin_m) << "seed " << seed;
  EXPECT_LE(max_m, kSoftMax_m) << "seed " << seed;
}

// Issue 10 item 16: on a terminal, watch is one line rewritten in place, never wider than the
// terminal (a wrapped line cannot be rewritten: the old 140-character line on an 80-column
// terminal scrolled a line per refresh). isactl runs on a pseudo-terminal of 80 columns.
TEST_F(EndToEnd, WatchOnATerminalIsOneLineRewrittenInPlace) {
  start_service();
  isa::client::Client observer(domain_);
  ASSERT_TRUE(observer.wait_for_status(actuator_, 20s).has_value());
  int master = -1;
  winsize size{};
  size.ws_col = 80;
  size.ws_row = 24;
  const pid_t pid = forkpty(&master, nullptr, nullptr, &size);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string domain = std::to_string(domain_);
    const std::string actuator = id();
    execl(ISACTL_EXE, ISACTL_EXE, "--domain", domain.c_str(), "--actuator", actuator.c_str(),
          "watch", "--duration-s", "0.5", static_cast<char*>(nullptr));
    _exit(127);
  }
  children_.push_back(pid);
  std::string out;
  char buffer[4096];
  for (;;) {  // until isactl exits (EIO on the master)
    const ssize_t n = read(master, buffer, sizeof buffer);
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  close(master);
  const std::optional<int> status = wait_exit(pid, 10s);
  ASSERT_TRUE(status.has_value());
  std::erase(children_, pid);
  EXPECT_EQ(WEXITSTATUS(*status), 0) << out;
  const std::string rewrite = "\r\033[K";
  std::size_t rewrites = 0;
  for (std::size_t at = out.find(rewrite); at != std::string::npos;
       at = out.find(rewrite, at + 1)) {
    ++rewrites;
    const std::size_t end = std::min(out.find('\r', at + 1), out.size());
    EXPECT_LT(end - at - rewrite.size(), 80u) << "a line wider than the terminal: " << out;
  }
  EXPECT_GE(rewrites, 3u) << out;                                 // ~10 Hz for 0.5 s, and the last
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;  // only the final newline
  EXPECT_NE(out.find("disabled"), std::string::npos) << out;
}

}  // namespace
