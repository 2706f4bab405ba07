// A Fast DDS 2.9 client (types generated from idl/isa.idl) against the real isa-service on a
// private loopback domain (issue 10 item 7): with the QoS idl/README.md asks of a foreign
// client it reads Telemetry and Status, claims and is answered, and an ENABLE is answered;
// with Fast DDS's default (infinite) liveliness its requests are refused and the service's
// log names its writers.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <regex>
#include <string>
#include <thread>

#include "service_fixture.hpp"

extern char** environ;

namespace isa::test {
namespace {

struct ClientRun {
  int status = -1;
  std::string output;
};

// Runs the Fast DDS client on `domain` (it stops itself: every wait has a timeout).
ClientRun run_client(dds_domainid_t domain, const std::string& extra = "") {
  const std::string command = std::string(ISA_FASTDDS_CLIENT_EXE) + " " + std::to_string(domain) +
                              " " + std::to_string(kActuatorId) + " " + extra + " 2>&1";
  ClientRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) run.output += buffer;
  run.status = pclose(pipe);
  return run;
}

class FastDds : public ServiceProcess {
 protected:
  // The service with its stdout and stderr in log_path_.
  void start_logged_service() {
    log_path_ = config_path_ + ".log";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::string exe = ISA_SERVICE_EXE, flag = "--config";
    char* argv[] = {exe.data(), flag.data(), config_path_.data(), nullptr};
    ASSERT_EQ(posix_spawn(&pid_, argv[0], &actions, nullptr, argv, environ), 0);
    posix_spawn_file_actions_destroy(&actions);
  }
  void TearDown() override {
    ServiceProcess::TearDown();
    if (!log_path_.empty()) std::remove(log_path_.c_str());
  }
  std::string log_path_;
};

TEST_F(FastDds, ClientReadsClaimsAndIsAnswered) {
  start_service();
  const ClientRun run = run_client(domain_);
  std::printf("%s", run.output.c_str());
  ASSERT_TRUE(WIFEXITED(run.status)) << run.output;
  EXPECT_EQ(WEXITSTATUS(run.status), 0) << run.output;
  EXPECT_TRUE(std::regex_search(run.output, std::regex("telemetry sequence [0-9]+ position")))
      << run.output;
  EXPECT_NE(run.output.find("status name rig state 1"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("claim code 0 owner isa-fastdds-client"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("enable code 0 state 1 -> 2"), std::string::npos) << run.output;
}

TEST_F(FastDds, DefaultLivelinessIsRefusedAndLogged) {
  start_logged_service();
  const ClientRun run = run_client(domain_, "--default-liveliness");
  ASSERT_TRUE(WIFEXITED(run.status)) << run.output;
  EXPECT_EQ(WEXITSTATUS(run.status), 1) << run.output;
  EXPECT_NE(run.output.find("FAILED the service's request readers did not match our writers"),
            std::string::npos)
      << run.output;
  // The monitor polls every 0.5 s: by now it has seen the refusals.
  std::this_thread::sleep_for(1s);
  const std::string log = read_text_file(log_path_);
  for (const char* topic : {"isa/v1/ownership_request", "isa/v1/state_command"}) {
    EXPECT_TRUE(std::regex_search(
        log, std::regex(std::string(topic) +
                        ": refused writer [0-9a-f]{24}:[0-9a-f]{8} of participant "
                        "[0-9a-f]{24}:000001c1 .*liveliness AUTOMATIC lease infinite, "
                        "required: AUTOMATIC \\(or stronger\\) lease <= 1 s")))
        << topic << " not named in the log:\n"
        << log;
  }
}

}  // namespace
}  // namespace isa::test
