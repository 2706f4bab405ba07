// The real isa-record process on a private loopback domain, fed by a Telemetry and Status
// publisher in this test: the issue's 10 s at 1 kHz with deliberately skipped sequence
// numbers, and SIGINT at a seeded random moment. These take wall time by nature.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "isa/idl/dds.hpp"
#include "isa/record/telemetry_csv.hpp"
#include "loopback.hpp"
#include "recording_parser.hpp"
#include "temporary_directory.hpp"

extern char** environ;

namespace isa::record {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// One actuator id per test: tests that run in parallel and happen to share a domain record
// only their own publisher's samples.
constexpr std::uint32_t kTenSecondsActuator = 4;
constexpr std::uint32_t kSigintActuator = 5;

// isa-record's summary line for one actuator ("summary: actuator_id=4 ... files=1").
struct ReportedSummary {
  std::map<std::string, std::string> values;
  std::vector<std::string> files;
  std::uint64_t number(const std::string& key) const { return std::stoull(values.at(key)); }
};

ReportedSummary parse_summary(const std::string& stdout_text, std::uint32_t actuator_id) {
  ReportedSummary summary;
  const std::string id = "actuator_id=" + std::to_string(actuator_id);
  std::stringstream lines(stdout_text);
  const std::regex pair(R"((\w+)=(\S+))");
  for (std::string line; std::getline(lines, line);) {
    if (line.find(id + " ") == std::string::npos) continue;
    if (line.starts_with("summary: ")) {
      for (auto it = std::sregex_iterator(line.begin(), line.end(), pair);
           it != std::sregex_iterator(); ++it)
        summary.values[(*it)[1]] = (*it)[2];
    } else if (line.starts_with("file: ")) {
      summary.files.push_back(line.substr(line.find("path=") + 5));
    }
  }
  return summary;
}

class RecordProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(directory_.path().empty());
    const std::string xml = directory_.path() + "/lo.xml";
    idl::test::write_loopback_config(xml);
    setenv("CYCLONEDDS_URI", ("file://" + xml).c_str(), 1);
    domain_ = 161 + getpid() % 30;  // record tests: domains 161..190
  }

  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  void start_recorder(std::uint32_t actuator_id, const std::vector<std::string>& extra) {
    std::vector<std::string> args = {ISA_RECORD_EXE,
                                     "--domain",
                                     std::to_string(domain_),
                                     "--actuator",
                                     std::to_string(actuator_id),
                                     "--output",
                                     directory_.path() + "/run"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path().c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_EQ(posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
  }

  // SIGINT, then the exit status (nullopt: still running after 20 s).
  std::optional<int> interrupt_recorder() {
    kill(pid_, SIGINT);
    const auto deadline = Clock::now() + 20s;
    while (Clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return status;
      }
      std::this_thread::sleep_for(10ms);
    }
    return std::nullopt;
  }

  std::string stdout_path() const { return directory_.path() + "/stdout.txt"; }
  std::string recorder_stdout() const {
    std::ifstream in(stdout_path());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  test::TemporaryDirectory directory_;
  dds_domainid_t domain_ = 0;
  pid_t pid_ = -1;
};

// The publisher side: Status (transient-local) and Telemetry, as the service publishes them.
struct Publisher {
  explicit Publisher(dds_domainid_t domain)
      : participant(domain),
        status_topic(participant),
        telemetry_topic(participant),
        status_writer(participant, status_topic),
        telemetry_writer(participant, telemetry_topic) {}

  idl::Participant participant;
  idl::Topic<isa_v2_Status> status_topic;
  idl::Topic<isa_v2_Telemetry> telemetry_topic;
  idl::Writer<isa_v2_Status> status_writer;
  idl::Writer<isa_v2_Telemetry> telemetry_writer;
};

// The issue's recorder test. The test skips a seeded set of sequence numbers; best-effort on
// loopback may lose a few more, so: the gaps isa-record reports equal the gaps in its file,
// every row in the file is a sample that was sent (all its fields), and every skipped number
// is missing from the file.
TEST_F(RecordProcess, TenSecondsAtOneKilohertzReportsTheGapsInItsFile) {
  Publisher publisher(domain_);
  ASSERT_GE(publisher.status_writer.write(test::test_status(kTenSecondsActuator)), 0);
  start_recorder(kTenSecondsActuator, {});
  ASSERT_TRUE(publisher.telemetry_writer.wait_for_readers(1, DDS_SECS(20)));
  ASSERT_TRUE(publisher.status_writer.wait_for_readers(1, DDS_SECS(20)));

  constexpr std::uint64_t kSamples = 10'000;
  std::mt19937 random(61);
  std::set<std::uint64_t> skipped;
  while (skipped.size() < 30) {
    const std::uint64_t start =
        std::uniform_int_distribution<std::uint64_t>(100, kSamples - 100)(random);
    const std::uint64_t length = std::uniform_int_distribution<std::uint64_t>(1, 4)(random);
    for (std::uint64_t s = start; s < start + length; ++s) skipped.insert(s);
  }
  auto next = Clock::now();
  for (std::uint64_t s = 1; s <= kSamples; ++s) {
    if (!skipped.contains(s)) {
      ASSERT_GE(publisher.telemetry_writer.write(test::patterned_telemetry(kTenSecondsActuator, s)),
                0);
    }
    next += 1ms;
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(200ms);  // let the last samples arrive before the signal
  const std::optional<int> status = interrupt_recorder();
  ASSERT_TRUE(status.has_value()) << "isa-record did not exit after SIGINT";
  ASSERT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 0);

  const ReportedSummary reported = parse_summary(recorder_stdout(), kTenSecondsActuator);
  ASSERT_EQ(reported.files.size(), 1u) << recorder_stdout();
  const test::ParsedRecording file = test::parse_recording(reported.files[0]);
  ASSERT_TRUE(file.problems.empty()) << file.problems.front();
  EXPECT_EQ(file.header.at("service_version"), "9.8.7");

  // The report describes the file.
  const test::FileGaps in_file = test::count_file_gaps(file.sequence_numbers);
  EXPECT_EQ(reported.number("samples"), file.rows.size());
  EXPECT_EQ(reported.number("lost"), in_file.lost);
  EXPECT_EQ(reported.number("gaps"), in_file.gaps);
  EXPECT_EQ(reported.number("restarts"), 0u);

  // The file holds only samples that were sent, exactly; everything skipped is missing.
  std::set<std::uint64_t> missing;
  for (std::uint64_t s = file.sequence_numbers.front(); s <= file.sequence_numbers.back(); ++s)
    missing.insert(s);
  for (std::size_t i = 0; i < file.rows.size(); ++i) {
    const std::uint64_t s = file.sequence_numbers[i];
    ASSERT_FALSE(skipped.contains(s)) << "row " << i << " has skipped sequence number " << s;
    ASSERT_EQ(file.rows[i], test::patterned_row(kTenSecondsActuator, s)) << "row " << i;
    missing.erase(s);
  }
  for (const std::uint64_t s : skipped) EXPECT_TRUE(missing.contains(s)) << s;
  const std::uint64_t lost_in_transport = missing.size() - skipped.size();
  // Samples sent before the recorder's reader had discovered the writer are not in the file;
  // neither are any best-effort loopback loses under load. A recorder that did not keep up
  // (keep-last 32 at 1 kHz) would lose much more than 5 %.
  EXPECT_LT(file.sequence_numbers.front(), kSamples / 20);
  EXPECT_LT(lost_in_transport, kSamples / 20);
  if (lost_in_transport == 0) {
    // Nothing lost on the way: the report is exactly the skipped pattern.
    std::uint64_t skipped_runs = 0;
    for (const std::uint64_t s : skipped) skipped_runs += skipped.contains(s - 1) ? 0 : 1;
    EXPECT_EQ(reported.number("lost"), skipped.size());
    EXPECT_EQ(reported.number("gaps"), skipped_runs);
  }
  std::string lost_runs;  // where transport lost samples: "first+count" each
  for (auto it = missing.begin(); it != missing.end();) {
    if (skipped.contains(*it)) {
      ++it;
      continue;
    }
    const std::uint64_t first = *it;
    std::uint64_t count = 0;
    for (; it != missing.end() && *it == first + count && !skipped.contains(*it); ++it) ++count;
    lost_runs += " " + std::to_string(first) + "+" + std::to_string(count);
  }
  std::printf(
      "sent %llu of %llu (skipped %zu), recorded %zu from %llu, lost in transport %llu:%s\n",
      static_cast<unsigned long long>(kSamples - skipped.size()),
      static_cast<unsigned long long>(kSamples), skipped.size(), file.rows.size(),
      static_cast<unsigned long long>(file.sequence_numbers.front()),
      static_cast<unsigned long long>(lost_in_transport), lost_runs.c_str());
}

// SIGINT at a seeded random moment while telemetry streams: exit 0, and every file parses
// completely (every row has every column).
TEST_F(RecordProcess, SigintAtARandomMomentLeavesCompleteFiles) {
  Publisher publisher(domain_);
  ASSERT_GE(publisher.status_writer.write(test::test_status(kSigintActuator)), 0);
  start_recorder(kSigintActuator, {"--rotate-s", "0.3"});
  ASSERT_TRUE(publisher.telemetry_writer.wait_for_readers(1, DDS_SECS(20)));

  std::atomic<bool> publishing{true};
  std::thread stream([&] {
    auto next = Clock::now();
    for (std::uint64_t s = 1; publishing.load(); ++s) {
      publisher.telemetry_writer.write(test::patterned_telemetry(kSigintActuator, s));
      next += 1ms;
      std::this_thread::sleep_until(next);
    }
  });
  std::mt19937 random(20261214);
  std::this_thread::sleep_for(
      std::chrono::milliseconds(std::uniform_int_distribution<int>(300, 1500)(random)));
  const std::optional<int> status = interrupt_recorder();
  publishing.store(false);
  stream.join();
  ASSERT_TRUE(status.has_value()) << "isa-record did not exit after SIGINT";
  ASSERT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 0);

  const ReportedSummary reported = parse_summary(recorder_stdout(), kSigintActuator);
  ASSERT_FALSE(reported.files.empty()) << recorder_stdout();
  std::uint64_t rows = 0;
  for (const std::string& path : reported.files) {
    const test::ParsedRecording file = test::parse_recording(path);
    EXPECT_TRUE(file.problems.empty()) << file.problems.front();
    EXPECT_EQ(file.columns.size(), columns().size());
    EXPECT_EQ(file.header.at("actuator_name"), "left_knee");
    rows += file.rows.size();
  }
  EXPECT_EQ(reported.number("samples"), rows);
  EXPECT_GT(rows, 0u);
}

}  // namespace
// Issue 10 items 13 and 15: ids outside the service's range (1..2^31-1) and a prefix in a
// directory that does not exist are refused, naming what is wrong; nothing is created.
TEST(RecordArguments, OutOfRangeIdsAndMissingDirectoriesAreRefused) {
  test::TemporaryDirectory directory;
  const std::string err = directory.path() + "/err.txt";
  const auto run = [&](const std::string& args) {
    const int status = std::system(
        (std::string(ISA_RECORD_EXE) + " " + args + " 2> " + err + " > /dev/null").c_str());
    std::ifstream in(err);
    std::stringstream text;
    text << in.rdbuf();
    return std::pair{WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
  };
  const auto [zero_code, zero_err] = run("--actuator 0 --duration-s 0.1");
  EXPECT_NE(zero_code, 0);
  EXPECT_NE(zero_err.find("--actuator"), std::string::npos) << zero_err;
  EXPECT_NE(run("--actuator 2147483648 --duration-s 0.1").first, 0);

  const std::string missing = directory.path() + "/no/such/dir";
  const auto [dir_code, dir_err] = run("--output " + missing + "/run --duration-s 0.1");
  EXPECT_EQ(dir_code, 1);
  EXPECT_NE(dir_err.find("the directory " + missing + " does not exist"), std::string::npos)
      << dir_err;
  EXPECT_FALSE(std::filesystem::exists(directory.path() + "/no"));
}

}  // namespace isa::record
