// plot_recording.py on a recording of a known response: two demand steps followed by an
// analytic second-order response (zeta 0.5, 20 Hz); --step-metrics must find both steps and
// give their rise, settling and overshoot as measured here on a 1 us grid, and the same
// figures as the C++ step metrics (isa::signal::step_metrics, which isa-sim and isactl use) on
// the same samples; the four PNGs are written. Skipped where python3 lacks numpy or
// matplotlib.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "isa/record/recorder.hpp"
#include "isa/signal/step_metrics.hpp"
#include "recording_parser.hpp"
#include "temporary_directory.hpp"

namespace isa::record {
namespace {

constexpr double kZeta = 0.5;
constexpr double kNaturalFrequency_rad_s = 2 * std::numbers::pi * 20.0;

// Unit step response of the second-order system, t >= 0.
double unit_step_response(double t) {
  if (t < 0) return 0.0;
  const double damped = kNaturalFrequency_rad_s * std::sqrt(1 - kZeta * kZeta);
  return 1 -
         std::exp(-kZeta * kNaturalFrequency_rad_s * t) *
             (std::cos(damped * t) + kZeta / std::sqrt(1 - kZeta * kZeta) * std::sin(damped * t));
}

struct Expected {
  double rise_ms, settling_ms, overshoot_pct;
};

Expected expected_metrics() {
  Expected e{0, 0, 0};
  double t10 = NAN, t90 = NAN, peak = 0, last_outside = 0;
  for (double t = 0; t < 0.4; t += 1e-6) {
    const double g = unit_step_response(t);
    if (std::isnan(t10) && g >= 0.1) t10 = t;
    if (std::isnan(t90) && g >= 0.9) t90 = t;
    peak = std::max(peak, g);
    if (std::abs(g - 1) > 0.02) last_outside = t;
  }
  e.rise_ms = (t90 - t10) * 1e3;
  e.settling_ms = last_outside * 1e3;
  e.overshoot_pct = (peak - 1) * 100;
  return e;
}

std::string python() {
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

std::string run(const std::string& command) {
  std::string output;
  if (FILE* pipe = popen((command + " 2>&1").c_str(), "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    if (pclose(pipe) != 0) output += "\nexit status non-zero";
  }
  return output;
}

// The recording's piston: 50 -> 54 mm at 0.1 s, 54 -> 52 mm at 0.5 s.
double piston_position_m(double t) {
  return 0.050 + 0.004 * unit_step_response(t - 0.1) - 0.002 * unit_step_response(t - 0.5);
}

// The C++ step metrics of the recording's samples over [begin_s, end_s) (each step's window
// as the script takes it: from the step to the end of its new level).
signal::StepMetrics cpp_metrics(double begin_s, double end_s, double start_m, double step_m) {
  std::vector<double> t, y;
  for (int k = 0; k < 1000; ++k) {
    if (k * 1e-3 < begin_s - 1e-9 || k * 1e-3 >= end_s - 1e-9) continue;
    t.push_back(k * 1e-3);
    y.push_back(piston_position_m(t.back()));
  }
  return signal::step_metrics(t, y, begin_s, start_m, step_m);
}

TEST(PlotScript, StepMetricsAndPlotsOfAKnownResponse) {
  if (std::system((python() + " -c 'import numpy, matplotlib' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << python() << " has no numpy/matplotlib";
  test::TemporaryDirectory directory;
  RecordingOptions options;
  options.output_prefix = directory.path() + "/known-";
  options.info = {"isa-record test", "2026-12-14T00:00:00Z"};
  {
    Recorder recorder(options, {});
    recorder.on_status(test::test_status(1), 0);
    // Steps: 50 -> 54 mm at 0.1 s, 54 -> 52 mm at 0.5 s; 1 s at 1 kHz.
    for (int k = 0; k < 1000; ++k) {
      const double t = k * 1e-3;
      isa_v2_Telemetry sample = test::patterned_telemetry(1, static_cast<std::uint64_t>(k + 1));
      sample.sample_time_ns = static_cast<std::int64_t>(k) * 1'000'000;
      sample.demand_position_m = k < 100 ? 0.050 : (k < 500 ? 0.054 : 0.052);
      sample.piston_position_m = piston_position_m(t);
      recorder.on_telemetry(sample, sample.sample_time_ns);
    }
    recorder.finish(1'000'000'000);
  }
  const std::string csv = options.output_prefix + "actuator1-000.csv";
  const std::string plots = directory.path() + "/plots";
  const std::string output =
      run(python() + " " + ISA_SOURCE_DIR + "/client/record/plot_recording.py " + csv + " --out " +
          plots + " --step-metrics");
  for (const char* figure : {"position", "pressures", "spool", "smc"}) {
    const std::string png = plots + "/known-actuator1-000-" + figure + ".png";
    EXPECT_TRUE(std::filesystem::exists(png) && std::filesystem::file_size(png) > 1000)
        << png << "\n"
        << output;
  }

  // Rows of the step table: step time_s from_mm to_mm rise_ms settling_ms overshoot_pct settled
  std::vector<std::vector<std::string>> steps;
  std::stringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    std::stringstream cells(line);
    std::vector<std::string> row;
    for (std::string cell; cells >> cell;) row.push_back(cell);
    if (row.size() == 8 && std::isdigit(static_cast<unsigned char>(row[0][0])))
      steps.push_back(row);
  }
  ASSERT_EQ(steps.size(), 2u) << output;
  const Expected expected = expected_metrics();
  const double step_times[] = {0.1, 0.5};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_NEAR(std::stod(steps[i][1]), step_times[i], 1e-9) << output;
    EXPECT_NEAR(std::stod(steps[i][4]), expected.rise_ms, 0.2) << output;
    EXPECT_NEAR(std::stod(steps[i][5]), expected.settling_ms, 0.3) << output;
    EXPECT_NEAR(std::stod(steps[i][6]), expected.overshoot_pct, 0.1) << output;
    EXPECT_EQ(steps[i][7], "yes") << output;
  }
  // The same figures as the C++ metrics, to the script's printed precision (0.01).
  const signal::StepMetrics cpp[] = {cpp_metrics(0.1, 0.5, 0.050, 0.004),
                                     cpp_metrics(0.5, 1.0, 0.054, -0.002)};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_NEAR(std::stod(steps[i][4]), cpp[i].rise_time_s * 1e3, 0.006) << "step " << i + 1;
    EXPECT_NEAR(std::stod(steps[i][5]), cpp[i].settling_time_s * 1e3, 0.006) << "step " << i + 1;
    EXPECT_NEAR(std::stod(steps[i][6]), cpp[i].overshoot_pct, 0.006) << "step " << i + 1;
    EXPECT_TRUE(cpp[i].settled) << "step " << i + 1;
  }
  EXPECT_EQ(steps[0][2], "50.000");
  EXPECT_EQ(steps[1][3], "52.000");
}

}  // namespace
}  // namespace isa::record
