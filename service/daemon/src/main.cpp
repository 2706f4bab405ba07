// isa-service: the ISA actuator service daemon (design.md). See service/daemon/src/service.hpp.
#include <signal.h>
#include <spdlog/spdlog.h>
#include <string.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>

#include "isa/config/field_visitor.hpp"
#include "isa/service/service_config.hpp"
#include "service.hpp"

namespace {

constexpr int kExitConfigError = 2;

// What a signal does, for --help: one place, said as the code does it.
constexpr const char kSignalsHelp[] =
    "Signals: SIGTERM, SIGINT and SIGHUP stop the service safely: ACTIVE actuators decelerate "
    "to HOLD (at most 2 s), every actuator is DISABLED (valve to null), the final Status is "
    "published, exit code 0. SIGHUP is a stop, not ignored: a service whose terminal hung up "
    "has lost whoever started it; run it under systemd, nohup or setsid to outlive a terminal.";

std::string default_config_path() {
  const std::filesystem::path installed =
      std::filesystem::path(ISA_INSTALL_DATADIR) / "isa-service.yaml";
  if (std::filesystem::exists(installed)) return installed.string();
  return std::string(ISA_SOURCE_DIR) + "/service/service_config/isa-service.yaml";
}

// Loads and validates; prints every problem and returns false on error.
bool load(const std::string& path, isa::service::ServiceConfig& config) {
  try {
    config = isa::service::load_service_config(path);
  } catch (const isa::config::ConfigError& e) {
    for (const std::string& problem : e.problems()) std::fprintf(stderr, "%s\n", problem.c_str());
    return false;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isa-service: real-time networked motion control of the Moog ISA over DDS"};
  std::string config_path = default_config_path();
  bool check_only = false;
  int command_poll_ms = 5;
  app.add_option("--config", config_path, "service configuration file (YAML)")
      ->capture_default_str();
  app.add_flag("--check-config", check_only,
               "load and validate the configuration, print any problems and exit "
               "(0: fine, 2: errors)");
  app.add_option("--command-poll-ms", command_poll_ms,
                 "the command loop wakes on every request and at least this often: how late "
                 "the setpoint watchdog, a STOPPING's end and the 2 Hz Status may be seen to")
      ->check(CLI::Range(1, 60000))
      ->capture_default_str();
  app.set_version_flag("--version", std::string("isa-service ") + ISA_VERSION);
  app.footer(kSignalsHelp);
  CLI11_PARSE(app, argc, argv);

  isa::service::ServiceConfig config;
  if (!load(config_path, config)) return kExitConfigError;
  if (check_only) {
    std::printf("%s: configuration OK (%zu actuator(s), domain %d)\n", config_path.c_str(),
                config.actuators.size(), config.dds.domain_id);
    return 0;
  }

  // Every thread (Cyclone's included) inherits this mask: only the signal thread gets them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  spdlog::info("isa-service {} starting with {}", ISA_VERSION, config_path);
  try {
    isa::daemon::ServiceOptions options;
    options.command_poll_ns = static_cast<std::int64_t>(command_poll_ms) * 1'000'000;
    isa::daemon::Service service(std::move(config), options);
    std::thread signal_thread([&service, signals] {
      int received = 0;
      sigwait(&signals, &received);
      spdlog::info("signal {} ({}) received: stopping", received, strsignal(received));
      service.request_stop();
    });
    signal_thread.detach();
    const int code = service.run();
    spdlog::info("isa-service stopped");
    spdlog::shutdown();
    return code;
  } catch (const isa::config::ConfigError& e) {
    for (const std::string& problem : e.problems()) spdlog::error("{}", problem);
    return kExitConfigError;
  } catch (const std::exception& e) {
    spdlog::error("start-up failed: {}", e.what());
    return 1;
  }
}
