// isa-record: records the Telemetry of one, several or all actuators of a DDS domain to CSV,
// with the provenance from their Status (client/record/README.md). DDS through isa::client:
// its TelemetrySubscription (waitset, batches, interrupt()) and the Client's latest Status
// per actuator.
#include <pthread.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "isa/client/client.hpp"
#include "isa/client/telemetry_subscription.hpp"
#include "isa/client/text.hpp"
#include "isa/idl/ranges.hpp"
#include "isa/record/recorder.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kExitError = 1;
// The longest wait on the waitset: the period of the Status, flush and duration checks.
constexpr std::int64_t kPollInterval_ns = 100'000'000;
constexpr const char kClientName[] = "isa-record";

// Flags that take a non-negative number: "-1 is outside [0, inf)".
const CLI::Validator kNonNegative(
    [](std::string& text) {
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0') return text + " is not a number";
      return value >= 0 && std::isfinite(value) ? std::string() : text + " is outside [0, inf)";
    },
    "NUMBER >= 0");

// Takes SIGINT/SIGTERM (blocked in every other thread) on a thread of its own and calls
// on_signal once. The destructor ends the thread if no signal came (the duration ended, or
// an error unwinds main).
class SignalWaiter {
 public:
  SignalWaiter(const sigset_t& signals, std::function<void()> on_signal)
      : thread_([this, signals, on_signal = std::move(on_signal)] {
          int received = 0;
          sigwait(&signals, &received);
          if (finished_.load()) return;
          signalled_.store(true);
          on_signal();
        }) {}
  ~SignalWaiter() {
    finished_.store(true);
    pthread_kill(thread_.native_handle(), SIGTERM);  // dropped if the thread is past sigwait
    thread_.join();
  }
  SignalWaiter(const SignalWaiter&) = delete;
  SignalWaiter& operator=(const SignalWaiter&) = delete;

  bool signalled() const { return signalled_.load(); }

 private:
  std::atomic<bool> finished_{false};
  std::atomic<bool> signalled_{false};
  std::thread thread_;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

std::string utc_now(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[64];
  std::strftime(text, sizeof text, format, &utc);
  return text;
}

// --output: a directory (existing, or ending in '/': created, with its parents, since that is
// what the trailing '/' asks for) gets files named isa-record-<UTC start>-actuator<id>-<n>.csv;
// anything else is a prefix, <output>-actuator..., whose directory must exist: a typo in a
// prefix's directory is refused rather than created.
std::string file_prefix(const std::string& output, const std::string& stamp) {
  if (output.ends_with('/') || fs::is_directory(output)) {
    fs::create_directories(output);
    return (fs::path(output) / ("isa-record-" + stamp + "-")).string();
  }
  const fs::path parent = fs::path(output).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw std::runtime_error("--output " + output + ": the directory " + parent.string() +
                             " does not exist (end --output with '/' to have it created)");
  return output + "-";
}

// Two services publishing one actuator id: who they are, from their Status; empty if not.
std::string sources_of(const isa::client::ActuatorInfo& info) {
  const auto who = [](const isa_v2_Status& s) {
    return isa::client::text_of(s.service_host) + " pid " + std::to_string(s.service_pid);
  };
  if (info.other_publishers.empty() && info.status.conflict[0] == '\0') return {};
  std::string text = "published by " + who(info.status);
  for (const isa_v2_Status& other : info.other_publishers) text += " and " + who(other);
  if (info.status.conflict[0] != '\0')
    text += " (the service says: " + isa::client::text_of(info.status.conflict) + ")";
  return text;
}

void print_summary(const std::vector<isa::record::ActuatorSummary>& summary,
                   const std::set<std::uint32_t>& requested) {
  std::set<std::uint32_t> unseen = requested;
  for (const isa::record::ActuatorSummary& a : summary) {
    unseen.erase(a.actuator_id);
    std::printf(
        "summary: actuator_id=%u name=%s samples=%llu lost=%llu gaps=%llu restarts=%llu "
        "silences=%llu files=%zu%s%s\n",
        a.actuator_id, a.actuator_name.empty() ? "unknown" : a.actuator_name.c_str(),
        static_cast<unsigned long long>(a.sequence.samples),
        static_cast<unsigned long long>(a.sequence.lost),
        static_cast<unsigned long long>(a.sequence.gaps),
        static_cast<unsigned long long>(a.sequence.restarts),
        static_cast<unsigned long long>(a.silences), a.files.size(),
        a.conflict.empty() ? "" : " stopped=", a.conflict.c_str());
    for (const std::string& file : a.files)
      std::printf("file: actuator_id=%u path=%s\n", a.actuator_id, file.c_str());
  }
  for (const std::uint32_t id : unseen)
    std::printf("summary: actuator_id=%u name=unknown samples=0 (no telemetry seen)\n", id);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isa-record: record the Telemetry of ISA actuators to CSV, with provenance"};
  int domain = 0;
  std::vector<std::uint32_t> actuator_ids;
  std::string output = ".";
  double duration_s = 0.0;
  double rotate_mb = 0.0;
  double rotate_s = 0.0;
  bool quiet = false;
  app.add_option("--domain", domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  app.add_option("--actuator", actuator_ids,
                 "actuator id to record (repeatable; default: all seen), 1..2147483647")
      ->check(CLI::Range(isa::idl::ranges::kActuatorIdMin, isa::idl::ranges::kActuatorIdMax));
  app.add_option("--output", output,
                 "directory (existing, or ending in '/') or file-name prefix of the CSV files")
      ->capture_default_str();
  app.add_option("--duration-s", duration_s, "how long to record [s] (0: until SIGINT/SIGTERM)")
      ->check(kNonNegative);
  app.add_option("--rotate-mb", rotate_mb, "start a new file before one grows past this [MB]")
      ->check(kNonNegative);
  app.add_option("--rotate-s", rotate_s, "start a new file when one is this old [s]")
      ->check(kNonNegative);
  app.add_flag("--quiet", quiet, "print nothing but errors (no start line, no summary)");
  app.set_version_flag("--version", std::string("isa-record ") + ISA_VERSION);
  CLI11_PARSE(app, argc, argv);

  // Only the signal thread takes SIGINT/SIGTERM (Cyclone's threads inherit this mask).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  const std::set<std::uint32_t> requested(actuator_ids.begin(), actuator_ids.end());
  try {
    isa::record::RecordingOptions options;
    options.output_prefix = file_prefix(output, utc_now("%Y%m%dT%H%M%SZ"));
    options.rotation.max_bytes = static_cast<std::uint64_t>(rotate_mb * 1e6);
    options.rotation.max_duration_ns = static_cast<std::int64_t>(rotate_s * 1e9);
    options.info.recorder_version =
        std::string("isa-record ") + ISA_VERSION + " (git " + ISA_GIT_REVISION + ")";
    options.info.start_time_utc = utc_now("%Y-%m-%dT%H:%M:%SZ");
    isa::record::Recorder recorder(options, requested);
    isa::client::Client client(domain, kClientName);
    isa::client::TelemetrySubscription telemetry(client, actuator_ids);

    const SignalWaiter signal_waiter(signals, [&telemetry] { telemetry.interrupt(); });
    if (!quiet)
      std::fprintf(stderr, "isa-record: domain %d, %s, files %s*.csv\n", domain,
                   requested.empty() ? "all actuators" : "selected actuators",
                   options.output_prefix.c_str());

    const std::int64_t start_ns = now_ns();
    const std::int64_t end_ns =
        duration_s > 0 ? start_ns + static_cast<std::int64_t>(duration_s * 1e9) : INT64_MAX;
    // Status first in each batch, so the provenance of new actuators is known when their
    // telemetry is written; then every telemetry sample waiting.
    auto take_batch = [&] {
      for (const isa::client::ActuatorInfo& actuator : client.actuators()) {
        if (const std::string sources = sources_of(actuator); !sources.empty())
          recorder.on_conflict(actuator.status.actuator_id, sources, now_ns());
        recorder.on_status(actuator.status, now_ns());
      }
      for (auto batch = telemetry.take(); !batch.empty(); batch = telemetry.take())
        for (const isa_v2_Telemetry& sample : batch) recorder.on_telemetry(sample, now_ns());
      recorder.poll(now_ns());
      for (const std::string& notice : recorder.take_notices())
        if (!quiet) std::fprintf(stderr, "isa-record: %s\n", notice.c_str());
    };
    for (std::int64_t now = start_ns; !signal_waiter.signalled() && now < end_ns; now = now_ns()) {
      telemetry.wait(std::chrono::nanoseconds(std::min(kPollInterval_ns, end_ns - now)));
      take_batch();
    }
    take_batch();  // what arrived with the stop
    recorder.finish(now_ns());
    if (!quiet) print_summary(recorder.summary(), requested);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isa-record: %s\n", e.what());
    return kExitError;
  }
  return 0;
}
