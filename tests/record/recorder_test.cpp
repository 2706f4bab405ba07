// The recorder core, driven directly with simulated time: files, header and provenance,
// waiting for Status, gap counting against the file, rotation, flushing, no torn rows.
#include "isa/record/recorder.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "../control/allocation_counter.hpp"
#include "recording_parser.hpp"
#include "temporary_directory.hpp"

namespace isa::record {
namespace {

using test::parse_recording;
using test::patterned_telemetry;
using test::test_status;

constexpr std::int64_t kMillisecond_ns = 1'000'000;
constexpr std::uint32_t kActuator = 3;

class RecorderTest : public ::testing::Test {
 protected:
  RecordingOptions options() const {
    RecordingOptions o;
    o.output_prefix = directory_.path() + "/run-";
    o.info = {"isa-record 1.2.3 (git test)", "2026-12-14T00:00:00Z"};
    return o;
  }

  // Telemetry at 1 kHz of simulated time, sequence numbers `first`.. (skipping `skipped`).
  static void feed(Recorder& recorder, std::uint64_t first, std::uint64_t count,
                   std::int64_t& now_ns, const std::set<std::uint64_t>& skipped = {}) {
    for (std::uint64_t s = first; s < first + count; ++s) {
      now_ns += kMillisecond_ns;
      if (!skipped.contains(s)) recorder.on_telemetry(patterned_telemetry(kActuator, s), now_ns);
      recorder.poll(now_ns);
    }
  }

  static std::vector<test::ParsedRecording> parse_all(const ActuatorSummary& summary) {
    std::vector<test::ParsedRecording> files;
    for (const std::string& path : summary.files) {
      files.push_back(parse_recording(path));
      EXPECT_TRUE(files.back().problems.empty()) << path << ": " << files.back().problems.front();
    }
    return files;
  }

  test::TemporaryDirectory directory_;
};

TEST_F(RecorderTest, HeaderCarriesProvenanceTuningAndColumns) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 1, 50, now);
  recorder.finish(now);

  const std::vector<ActuatorSummary> summary = recorder.summary();
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0].actuator_name, "left_knee");
  ASSERT_EQ(summary[0].files.size(), 1u);
  EXPECT_EQ(summary[0].files[0], directory_.path() + "/run-actuator3-000.csv");
  const test::ParsedRecording file = parse_recording(summary[0].files[0]);
  ASSERT_TRUE(file.problems.empty()) << file.problems.front();
  const std::map<std::string, std::string> expected = {
      {"format", "isa-record csv 1"},
      {"recorder_version", "isa-record 1.2.3 (git test)"},
      {"start_time_utc", "2026-12-14T00:00:00Z"},
      {"file_index", "0"},
      {"actuator_id", "3"},
      {"actuator_name", "left_knee"},
      {"service_version", "9.8.7"},
      {"git_revision", "abc1234-dirty"},
      {"plant_parameter_file", "/etc/isa/plant.yaml"},
      {"backend", "simulated"},
      {"controller_kind", "sliding_mode"},
      {"demand_source", "linear_filter"},
      {"smc.lambda_rad_s", "282.7433388230814"},
      {"smc.eta_m_s3", "500"},
      {"smc.gain_bound", "1.48"},
      {"smc.g_factor", "0.32"},
      {"linear.damping_ratio", "0.7"},
      {"linear.phase_margin_rad", "1.0471975511965976"},
      {"linear.dual_gain_compensation", "true"},
      {"enum state", "0=INIT 1=DISABLED 2=HOLD 3=ACTIVE 4=STOPPING 5=FAULT"},
  };
  for (const auto& [key, value] : expected) {
    ASSERT_TRUE(file.header.contains(key)) << key;
    EXPECT_EQ(file.header.at(key), value) << key;
  }
  EXPECT_TRUE(file.header.contains("bits active_faults"));
  EXPECT_TRUE(file.header.contains("columns"));
  EXPECT_EQ(file.columns.size(), columns().size());
  ASSERT_EQ(file.rows.size(), 50u);
  EXPECT_EQ(file.rows[9], test::patterned_row(kActuator, 10));
}

TEST_F(RecorderTest, TelemetryWaitsBrieflyForStatus) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  feed(recorder, 1, 300, now);  // 0.3 s: within the 1 s wait
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 301, 100, now);
  recorder.finish(now);
  const ActuatorSummary summary = recorder.summary().at(0);
  ASSERT_EQ(summary.files.size(), 1u);
  const test::ParsedRecording file = parse_recording(summary.files[0]);
  EXPECT_EQ(file.header.at("service_version"), "9.8.7");
  ASSERT_EQ(file.rows.size(), 400u);
  EXPECT_EQ(file.sequence_numbers.front(), 1u);
  EXPECT_EQ(summary.sequence.samples, 400u);
}

TEST_F(RecorderTest, ProvenanceIsUnknownWhenStatusNeverComesAndANewFileStartsWhenItDoes) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  feed(recorder, 1, 1500, now);  // past the 1 s wait: the first file opens as "unknown"
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 1501, 10, now);
  recorder.finish(now);
  const ActuatorSummary summary = recorder.summary().at(0);
  ASSERT_EQ(summary.files.size(), 2u);
  const std::vector<test::ParsedRecording> files = parse_all(summary);
  for (const char* key : {"actuator_name", "service_version", "git_revision",
                          "plant_parameter_file", "controller_kind", "smc.lambda_rad_s"})
    EXPECT_EQ(files[0].header.at(key), "unknown") << key;
  EXPECT_EQ(files[0].rows.size(), 1500u);
  EXPECT_EQ(files[1].header.at("service_version"), "9.8.7");
  EXPECT_EQ(files[1].header.at("file_index"), "1");
  EXPECT_EQ(files[1].rows.size(), 10u);
}

TEST_F(RecorderTest, ATuningChangeStartsANewFileAStateChangeDoesNot) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  isa_v2_Status status = test_status(kActuator);
  recorder.on_status(status, now);
  feed(recorder, 1, 100, now);
  status.state = isa_v2_STATE_ACTIVE;
  recorder.on_status(status, now);
  feed(recorder, 101, 100, now);
  status.smc.lambda_rad_s = 200.0;
  recorder.on_status(status, now);
  feed(recorder, 201, 100, now);
  recorder.finish(now);
  const ActuatorSummary summary = recorder.summary().at(0);
  ASSERT_EQ(summary.files.size(), 2u);
  const std::vector<test::ParsedRecording> files = parse_all(summary);
  EXPECT_EQ(files[0].rows.size(), 200u);
  EXPECT_EQ(files[0].header.at("smc.lambda_rad_s"), "282.7433388230814");
  EXPECT_EQ(files[1].rows.size(), 100u);
  EXPECT_EQ(files[1].header.at("smc.lambda_rad_s"), "200");
  EXPECT_EQ(summary.sequence.gaps, 0u);
}

TEST_F(RecorderTest, ReportedGapsEqualTheGapsInTheFileIncludingARestart) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  recorder.on_status(test_status(kActuator), now);
  std::mt19937 random(7);
  std::set<std::uint64_t> skipped;
  while (skipped.size() < 40)
    skipped.insert(std::uniform_int_distribution<std::uint64_t>(2, 4999)(random));
  feed(recorder, 1, 5000, now, skipped);
  feed(recorder, 1, 100, now);  // the service restarted
  recorder.finish(now);

  const ActuatorSummary summary = recorder.summary().at(0);
  const test::ParsedRecording file = parse_recording(summary.files.at(0));
  ASSERT_TRUE(file.problems.empty());
  const test::FileGaps in_file = test::count_file_gaps(file.sequence_numbers);
  EXPECT_EQ(summary.sequence.samples, file.rows.size());
  EXPECT_EQ(summary.sequence.lost, skipped.size());
  EXPECT_EQ(summary.sequence.lost, in_file.lost);
  EXPECT_EQ(summary.sequence.gaps, in_file.gaps);
  EXPECT_EQ(summary.sequence.restarts, 1u);
}

TEST_F(RecorderTest, RecordsOnlyTheActuatorsAskedFor) {
  Recorder recorder(options(), {1, 2});
  for (std::uint32_t id : {1u, 2u, 3u}) {
    recorder.on_status(test_status(id), 0);
    for (std::uint64_t s = 1; s <= 10; ++s) recorder.on_telemetry(patterned_telemetry(id, s), 0);
  }
  recorder.finish(0);
  const std::vector<ActuatorSummary> summary = recorder.summary();
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].actuator_id, 1u);
  EXPECT_EQ(summary[1].actuator_id, 2u);
  EXPECT_EQ(summary[1].sequence.samples, 10u);
  EXPECT_FALSE(std::filesystem::exists(directory_.path() + "/run-actuator3-000.csv"));
}

TEST_F(RecorderTest, RotationBySizeGivesSeveralFilesEachWithItsHeaderAndUnderTheLimit) {
  RecordingOptions o = options();
  o.rotation.max_bytes = 100'000;
  Recorder recorder(o, {});
  std::int64_t now = 0;
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 1, 3000, now);
  recorder.finish(now);
  const ActuatorSummary summary = recorder.summary().at(0);
  ASSERT_GE(summary.files.size(), 4u);
  std::uint64_t rows = 0;
  std::uint64_t next_sequence = 1;
  for (const test::ParsedRecording& file : parse_all(summary)) {
    EXPECT_LE(file.size_bytes, o.rotation.max_bytes);
    EXPECT_EQ(file.header.at("service_version"), "9.8.7");
    EXPECT_EQ(file.columns.size(), columns().size());
    ASSERT_FALSE(file.rows.empty());
    EXPECT_EQ(file.sequence_numbers.front(), next_sequence);  // nothing lost at a rotation
    next_sequence = file.sequence_numbers.back() + 1;
    rows += file.rows.size();
  }
  EXPECT_EQ(rows, 3000u);
  EXPECT_EQ(summary.sequence.lost, 0u);
}

TEST_F(RecorderTest, RotationByDurationStartsAFileEverySoOften) {
  RecordingOptions o = options();
  o.rotation.max_duration_ns = 500 * kMillisecond_ns;
  Recorder recorder(o, {});
  std::int64_t now = 0;
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 1, 2000, now);  // 2 s at 1 kHz: four files of 500 rows
  recorder.finish(now);
  const ActuatorSummary summary = recorder.summary().at(0);
  ASSERT_EQ(summary.files.size(), 4u);
  unsigned index = 0;
  for (const test::ParsedRecording& file : parse_all(summary)) {
    EXPECT_EQ(file.rows.size(), 500u);
    EXPECT_EQ(file.header.at("file_index"), std::to_string(index++));
    EXPECT_EQ(file.header.at("actuator_name"), "left_knee");
  }
  EXPECT_EQ(summary.files[3], directory_.path() + "/run-actuator3-003.csv");
}

TEST_F(RecorderTest, RowsReachTheFileWithinTheFlushInterval) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 1, 250, now);  // 250 ms: at least two 100 ms flushes happened
  const std::string path = recorder.summary().at(0).files.at(0);
  const std::size_t rows_on_disk = parse_recording(path).rows.size();
  EXPECT_GE(rows_on_disk, 150u);
  EXPECT_LE(rows_on_disk, 250u);
  now += 100 * kMillisecond_ns;
  recorder.poll(now);  // an idle stream is flushed too
  EXPECT_EQ(parse_recording(path).rows.size(), 250u);
}

TEST_F(RecorderTest, SteadyStateRecordingAllocatesNothing) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 1, 10, now);  // the file is open
  control::testing::AllocationCounter counter;
  feed(recorder, 11, 5000, now);
  EXPECT_EQ(counter.allocations(), 0);
}

TEST_F(RecorderTest, NeverOverwritesAFileAndSaysWhichOne) {
  const std::string path = directory_.path() + "/run-actuator3-000.csv";
  std::ofstream(path) << "precious\n";
  Recorder recorder(options(), {});
  recorder.on_status(test_status(kActuator), 0);
  try {
    recorder.on_telemetry(patterned_telemetry(kActuator, 1), 0);
    FAIL() << "no error for an existing file";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_recording(path).size_bytes, 9u);
}

// A recorder killed at a random moment (SIGKILL: no clean-up at all) leaves only whole rows.
TEST_F(RecorderTest, NoTornRowAfterAnAbortAtARandomMoment) {
  std::mt19937 random(42);
  for (int trial = 0; trial < 5; ++trial) {
    const std::uint64_t kill_after = std::uniform_int_distribution<std::uint64_t>(1, 20000)(random);
    RecordingOptions o = options();
    o.output_prefix += std::to_string(trial) + "-";
    o.flush.max_buffered_bytes = 4096;  // many small writes
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      Recorder recorder(o, {});
      std::int64_t now = 0;
      recorder.on_status(test_status(kActuator), now);
      for (std::uint64_t s = 1;; ++s) {
        now += kMillisecond_ns;
        recorder.on_telemetry(patterned_telemetry(kActuator, s), now);
        if (s == kill_after) raise(SIGKILL);
      }
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    const std::string path = o.output_prefix + "actuator3-000.csv";
    const test::ParsedRecording file = parse_recording(path);
    EXPECT_TRUE(file.problems.empty())
        << "killed after " << kill_after << ": " << file.problems.front();
    EXPECT_EQ(file.columns.size(), columns().size());
    EXPECT_LE(file.rows.size(), kill_after);
    for (std::size_t i = 0; i < file.rows.size(); ++i)
      ASSERT_EQ(file.rows[i], test::patterned_row(kActuator, i + 1)) << "row " << i;
  }
}

// Issue 10 item 15: the source going silent and coming back is said, and counted.
TEST_F(RecorderTest, SilenceAndReturnAreNoticed) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 1, 100, now);
  EXPECT_TRUE(recorder.take_notices().empty());
  for (int i = 0; i < 1500; ++i) recorder.poll(now += kMillisecond_ns);  // 1.5 s, nothing
  const std::vector<std::string> silent = recorder.take_notices();
  ASSERT_EQ(silent.size(), 1u);
  EXPECT_EQ(silent[0], "actuator 3: no telemetry for 1.0 s: the source is silent");
  feed(recorder, 1, 20, now);  // the service restarted
  const std::vector<std::string> back = recorder.take_notices();
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0], "actuator 3: telemetry back after 1.5 s");
  recorder.finish(now);
  EXPECT_EQ(recorder.summary().at(0).silences, 1u);
  EXPECT_EQ(recorder.summary().at(0).sequence.restarts, 1u);
}

// Issue 10 item 1 (recorder side): two sources of one id: the recording stops, the file holds
// only what came before, and the notice and summary say why.
TEST_F(RecorderTest, TwoSourcesStopTheRecording) {
  Recorder recorder(options(), {});
  std::int64_t now = 0;
  recorder.on_status(test_status(kActuator), now);
  feed(recorder, 1, 50, now);
  recorder.on_conflict(kActuator, "published by a pid 1 and b pid 2", now);
  feed(recorder, 51, 50, now);
  recorder.finish(now);
  const std::vector<std::string> notices = recorder.take_notices();
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_EQ(notices[0],
            "actuator 3: published by a pid 1 and b pid 2: recording stopped, so that no file "
            "mixes two sources");
  const ActuatorSummary summary = recorder.summary().at(0);
  EXPECT_EQ(summary.conflict, "published by a pid 1 and b pid 2");
  EXPECT_EQ(summary.sequence.samples, 50u);
  ASSERT_EQ(summary.files.size(), 1u);
  EXPECT_EQ(parse_recording(summary.files[0]).rows.size(), 50u);
}

}  // namespace
}  // namespace isa::record
