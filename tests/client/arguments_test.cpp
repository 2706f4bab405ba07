// isactl's conversions from user units (mm, Hz, deg) to SI, and its command parsing: values
// exact, bad values rejected with the flag, the value and the allowed range, and each step of
// a run parsed on its own (no option leaks into the next step).
#include "arguments.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "isa/client/motion.hpp"
#include "step_parser.hpp"

namespace {

using namespace isactl;

std::string usage_error(auto&& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(IsactlArguments, ConvertsUserUnitsToSi) {
  EXPECT_DOUBLE_EQ(position_m_from_mm("--to-mm", 50.0), 0.05);
  EXPECT_DOUBLE_EQ(position_m_from_mm("--to-mm", -2.5), -0.0025);  // the service checks stroke
  EXPECT_DOUBLE_EQ(positive_m_from_mm("--amplitude-mm", 1.0), 0.001);
  EXPECT_DOUBLE_EQ(non_negative_m_from_mm("--max-velocity-mm-s", 0.0), 0.0);
  EXPECT_DOUBLE_EQ(lambda_rad_s_from_hz("--lambda-hz", 45.0), 2.0 * std::numbers::pi * 45.0);
  EXPECT_DOUBLE_EQ(
      rad_from_deg("--phase-margin-deg", 60.0, isa::idl::ranges::kLinearPhaseMargin_rad),
      std::numbers::pi / 3.0);
}

TEST(IsactlArguments, RejectionsNameFlagValueAndRange) {
  EXPECT_EQ(usage_error([] { position_m_from_mm("--to-mm", NAN); }),
            "--to-mm = nan is outside the finite numbers");
  EXPECT_EQ(usage_error([] { positive_m_from_mm("--amplitude-mm", 0.0); }),
            "--amplitude-mm = 0 is outside (0, inf)");
  EXPECT_EQ(usage_error([] { positive_hz("--frequency-hz", -3.0); }),
            "--frequency-hz = -3 is outside (0, inf) Hz");
  EXPECT_EQ(usage_error([] { lambda_rad_s_from_hz("--lambda-hz", INFINITY); }),
            "--lambda-hz = inf is outside the finite numbers");
  EXPECT_EQ(usage_error([] {
              rad_from_deg("--phase-margin-deg", 180.0, isa::idl::ranges::kLinearPhaseMargin_rad);
            }),
            "--phase-margin-deg = 180 is outside [10, 85] deg");
  EXPECT_EQ(usage_error([] { count_in("--points", 257, 2, 256); }),
            "--points = 257 is outside [2, 256]");
  EXPECT_EQ(usage_error([] { non_negative_s("--duration-s", -1.0); }),
            "--duration-s = -1 is outside [0, inf) s");
}

TEST(IsactlSteps, MoveInSi) {
  const Step step = parse_step("move --to-mm 50 --max-velocity-mm-s 100");
  EXPECT_EQ(step.kind, StepKind::kMotion);
  EXPECT_EQ(step.motion.kind, isa_v2_MOTION_MOVE_TO);
  EXPECT_DOUBLE_EQ(step.motion.target_position_m, 0.05);
  EXPECT_DOUBLE_EQ(step.motion.max_velocity_m_s, 0.1);
  EXPECT_DOUBLE_EQ(step.motion.max_acceleration_m_s2, 0.0);
}

TEST(IsactlSteps, NoOptionLeaksIntoTheNextStep) {
  const Step first = parse_step("move --to-mm 50 --max-velocity-mm-s 10");
  const Step second = parse_step("move --to-mm 54");
  EXPECT_DOUBLE_EQ(first.motion.max_velocity_m_s, 0.01);
  EXPECT_DOUBLE_EQ(second.motion.max_velocity_m_s, 0.0);
  EXPECT_DOUBLE_EQ(second.motion.target_position_m, 0.054);
}

TEST(IsactlSteps, SweepAndSine) {
  const Step sweep = parse_step(
      "sweep --centre-mm 50 --amplitude-mm 1 --from-hz 2 --to-hz 80 --points 12 "
      "--measure-cycles 4");
  EXPECT_EQ(sweep.motion.kind, isa_v2_MOTION_SWEEP);
  EXPECT_DOUBLE_EQ(sweep.motion.amplitude_m, 0.001);
  EXPECT_DOUBLE_EQ(sweep.motion.start_frequency_Hz, 2.0);
  EXPECT_DOUBLE_EQ(sweep.motion.stop_frequency_Hz, 80.0);
  EXPECT_EQ(sweep.motion.frequency_count, 12u);
  EXPECT_EQ(sweep.motion.settle_cycles, isa::client::kDefaultSettleCycles);
  EXPECT_EQ(sweep.motion.measure_cycles, 4u);

  const Step sine = parse_step("sine --centre-mm 40 --amplitude-mm 2 --frequency-hz 5");
  EXPECT_EQ(sine.motion.kind, isa_v2_MOTION_SINE);
  EXPECT_DOUBLE_EQ(sine.motion.centre_position_m, 0.04);
  EXPECT_DOUBLE_EQ(sine.motion.duration_s, 0.0);
}

TEST(IsactlSteps, StateCommandsAndTune) {
  EXPECT_EQ(parse_step("quick-stop").state_command, isa_v2_STATE_COMMAND_QUICK_STOP);
  EXPECT_EQ(parse_step("activate").kind, StepKind::kStateCommand);
  const Step tune = parse_step("tune --lambda-hz 40 --controller linear");
  ASSERT_TRUE(tune.tuning.lambda_rad_s.has_value());
  EXPECT_DOUBLE_EQ(*tune.tuning.lambda_rad_s, 2.0 * std::numbers::pi * 40.0);
  EXPECT_EQ(tune.tuning.controller, isa_v2_CONTROLLER_LINEAR);
  EXPECT_FALSE(tune.tuning.demand_source.has_value());
  EXPECT_TRUE(tune.tuning.changes_smc());
  EXPECT_FALSE(tune.tuning.changes_linear());
}

TEST(IsactlSteps, BadStepsNameTheStep) {
  EXPECT_NE(usage_error([] { parse_step("move"); }).find("run step \"move\""), std::string::npos);
  EXPECT_NE(usage_error([] { parse_step("move --to-mm nan"); }).find("--to-mm = \"nan\""),
            std::string::npos);
  EXPECT_NE(usage_error([] { parse_step("fly --to-mm 3"); }), "");
  EXPECT_NE(usage_error([] { parse_step("tune"); }).find("nothing to change"), std::string::npos);
  EXPECT_NE(usage_error([] {
              parse_step("sweep --centre-mm 50 --amplitude-mm 1 --from-hz 9 --to-hz 3 --points 4");
            }).find("--to-hz"),
            std::string::npos);
}

// Issue 10 item 10: NaN was the "not given" marker, so `--lambda-hz nan` changed nothing and
// the tune went through with eta alone. Every number flag refuses NaN, inf and malformed text.
TEST(IsactlSteps, NanInfAndMalformedNumbersAreRefusedNamingTheFlag) {
  EXPECT_EQ(usage_error([] { parse_step("tune --lambda-hz nan --eta-m-s3 400"); }),
            "run step \"tune --lambda-hz nan --eta-m-s3 400\": --lambda-hz = \"nan\" is not a "
            "finite number");
  const std::pair<const char*, const char*> cases[] = {
      {"tune --eta-m-s3 inf", "--eta-m-s3"},
      {"tune --gain-bound -inf", "--gain-bound"},
      {"tune --g-factor 1x", "--g-factor"},
      {"tune --damping-ratio NaN", "--damping-ratio"},
      {"tune --phase-margin-deg 6O", "--phase-margin-deg"},
      {"move --to-mm 5 --max-jerk-mm-s3 nan", "--max-jerk-mm-s3"},
      {"sine --centre-mm 50 --amplitude-mm 1 --frequency-hz inf", "--frequency-hz"},
      {"sweep --centre-mm 50 --amplitude-mm 1e999 --from-hz 2 --to-hz 8 --points 3",
       "--amplitude-mm"},
      {"watch --duration-s nan", "--duration-s"},
      {"step --to-mm 0x10", "--to-mm"},
  };
  for (const auto& [text, flag] : cases) {
    const std::string error = usage_error([&] { parse_step(text); });
    EXPECT_NE(error.find(std::string(flag) + " = \""), std::string::npos) << text << ": " << error;
    EXPECT_NE(error.find("is not a finite number"), std::string::npos) << text << ": " << error;
  }
  EXPECT_DOUBLE_EQ(number_of("--to-mm", "-2.5e1"), -25.0);
}

// Issue 10 item 14: limits in the user's unit, from the shared range table (not SI prose).
TEST(IsactlSteps, TuningRangesInTheUsersUnits) {
  EXPECT_EQ(
      usage_error([] { parse_step("tune --lambda-hz 151"); }),
      "run step \"tune --lambda-hz 151\": --lambda-hz = 151 is outside [0.000159155, 150] Hz");
  EXPECT_NE(usage_error([] {
              parse_step("tune --phase-margin-deg 90");
            }).find("--phase-margin-deg = 90 is outside [10, 85] deg"),
            std::string::npos);
  EXPECT_NE(usage_error([] {
              parse_step("tune --gain-bound 0.5");
            }).find("--gain-bound = 0.5 is outside [1, 10]"),
            std::string::npos);
  EXPECT_NE(usage_error([] {
              parse_step("tune --eta-m-s3 -1");
            }).find("--eta-m-s3 = -1 is outside [0, 1e+06] m/s^3"),
            std::string::npos);
  // The edges are inside (inclusive ranges).
  EXPECT_DOUBLE_EQ(*parse_step("tune --lambda-hz 150").tuning.lambda_rad_s,
                   isa::idl::ranges::kSmcLambda_rad_s.max);
}

// Issue 10 item 14: a typo'd run step names the unknown command.
TEST(IsactlSteps, UnknownRunStepIsNamed) {
  const std::string error = usage_error([] { parse_step("stpe --to-mm 3"); });
  EXPECT_NE(error.find("unknown command \"stpe\""), std::string::npos) << error;
  EXPECT_NE(error.find("step"), std::string::npos) << error;
  EXPECT_EQ(error.find("A subcommand is required"), std::string::npos) << error;
}

// Issue 10 item 13: one id range everywhere (the service's configuration: 1..2^31-1).
TEST(IsactlArguments, ActuatorIdsInTheServicesRange) {
  EXPECT_EQ(actuator_id_of("--actuator", 2147483647), 2147483647u);
  EXPECT_EQ(usage_error([] { actuator_id_of("--actuator", 2147483648LL); }),
            "--actuator = 2147483648 is outside [1, 2147483647]");
  EXPECT_EQ(usage_error([] { actuator_id_of("--actuator", 0); }),
            "--actuator = 0 is outside [1, 2147483647]");
}

// Issue 10 item 12: a move's own duration counts towards its wait (a 35 mm move at 5 mm/s).
TEST(IsactlSteps, AMoveWaitsForItsOwnDuration) {
  const Step move = parse_step("move --to-mm 41 --max-velocity-mm-s 5");
  EXPECT_GT(isa::client::expected_duration_s(move.motion, 0.006), 7.0);
  EXPECT_EQ(isa::client::expected_duration_s(move.motion), 0.0);  // start unknown
}

// Against closed forms: cruise at v (d / v, plus v / a with an acceleration limit), a
// bang-bang acceleration (2 sqrt(d / a)), and jerk only (four ramps of T/4: T = 4 (d / 2j)^(1/3)).
TEST(MotionDuration, RestToRestAgainstClosedForms) {
  using isa::client::rest_to_rest_time_s;
  EXPECT_NEAR(rest_to_rest_time_s(0.035, 0.005, 0.0, 0.0), 7.0, 1e-12);
  EXPECT_NEAR(rest_to_rest_time_s(0.035, 0.005, 1.0, 0.0), 7.0 + 0.005, 1e-12);
  EXPECT_NEAR(rest_to_rest_time_s(-0.004, 0.0, 2.0, 0.0), 2.0 * std::sqrt(0.004 / 2.0), 1e-9);
  EXPECT_NEAR(rest_to_rest_time_s(0.002, 0.0, 0.0, 1000.0), 4.0 * std::cbrt(0.002 / 2000.0), 1e-9);
  EXPECT_EQ(rest_to_rest_time_s(0.01, 0.0, 0.0, 0.0), 0.0);
}

}  // namespace
