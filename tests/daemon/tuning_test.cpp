// Tuning decisions: ranges with the field named, the controller switch only in DISABLED or
// HOLD, the linear design made on the network side, untouched parts kept.
#include "tuning.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "isa/idl/v1_compat.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::daemon {
namespace {

constexpr double kLambdaMax = 2.0 * 3.14159265358979323846 * 50.0;

class Tuning : public ::testing::Test {
 protected:
  Tuning() : model_(plant::default_plant_params()) {
    current_.linear_design = control::design_linear_controller(model_, current_.linear);
    request_.controller_kind = isa_v2_CONTROLLER_SLIDING_MODE;
    request_.demand_source = isa_v2_DEMAND_CONSTRAINED_TRAJECTORY;
  }
  control::NominalModel model_;
  ActiveTuning current_;
  isa_v2_TuningRequest request_{};
};

TEST_F(Tuning, OutOfRangeGainsAreRejectedNamingTheField) {
  request_.has_smc = true;
  request_.smc = {2000.0, 500.0, 0.5, 0.32, isa_v2_INVERSION_PIECEWISE};
  const TuningDecision d =
      decide_tuning(request_, current_, service::State::kActive, model_, kLambdaMax);
  EXPECT_EQ(d.verdict.code, isa_v2_RESULT_REJECTED_INVALID);
  EXPECT_NE(d.verdict.reason.find("lambda_rad_s = 2000"), std::string::npos) << d.verdict.reason;
  EXPECT_NE(d.verdict.reason.find("gain_bound = 0.5"), std::string::npos) << d.verdict.reason;
}

TEST_F(Tuning, ControllerSwitchOnlyInDisabledOrHold) {
  request_.controller_kind = isa_v2_CONTROLLER_LINEAR;
  for (service::State s :
       {service::State::kActive, service::State::kStopping, service::State::kFault}) {
    EXPECT_EQ(decide_tuning(request_, current_, s, model_, kLambdaMax).verdict.code,
              isa_v2_RESULT_REJECTED_STATE)
        << service::to_string(s);
  }
  for (service::State s : {service::State::kDisabled, service::State::kHold}) {
    const TuningDecision d = decide_tuning(request_, current_, s, model_, kLambdaMax);
    EXPECT_TRUE(d.verdict.accepted()) << d.verdict.reason;
    EXPECT_EQ(d.tuning.controller, control::ControllerKind::kLinear);
  }
}

TEST_F(Tuning, AcceptedLinearTuningCarriesItsDesignAndKeepsTheRest) {
  request_.has_linear = true;
  request_.linear = {0.5, 50.0 * M_PI / 180.0, false};
  request_.demand_source = isa_v2_DEMAND_LINEAR_FILTER;
  const TuningDecision d =
      decide_tuning(request_, current_, service::State::kActive, model_, kLambdaMax);
  ASSERT_TRUE(d.verdict.accepted()) << d.verdict.reason;
  const control::LinearDesign expected = control::design_linear_controller(model_, d.tuning.linear);
  EXPECT_EQ(d.tuning.linear_design.proportional_gain, expected.proportional_gain);
  EXPECT_NE(d.tuning.linear_design.proportional_gain, current_.linear_design.proportional_gain);
  EXPECT_EQ(d.tuning.demand_source, control::DemandSource::kLinearFilter);
  EXPECT_EQ(d.tuning.smc.lambda_rad_s, current_.smc.lambda_rad_s);  // has_smc false: kept
}

TEST_F(Tuning, SmcInversionIsTakenFromTheRequestAndChecked) {
  request_.has_smc = true;
  request_.smc = {2.0 * M_PI * 40.0, 600.0, 1.5, 0.3, isa_v2_INVERSION_EXACT};
  TuningDecision d = decide_tuning(request_, current_, service::State::kActive, model_, kLambdaMax);
  ASSERT_TRUE(d.verdict.accepted()) << d.verdict.reason;
  EXPECT_EQ(d.tuning.smc.eta_m_s3, 600.0);
  EXPECT_EQ(d.tuning.smc.inversion, control::GainInversionKind::kExact);
  isa_v2_SmcTuning published{};
  to_idl(d.tuning.smc, published);
  EXPECT_EQ(published.inversion, isa_v2_INVERSION_EXACT);

  request_.smc.inversion = static_cast<isa_v2_GainInversion>(2);
  d = decide_tuning(request_, current_, service::State::kActive, model_, kLambdaMax);
  EXPECT_EQ(d.verdict.code, isa_v2_RESULT_REJECTED_INVALID);
  EXPECT_NE(d.verdict.reason.find("inversion = 2"), std::string::npos) << d.verdict.reason;
}

TEST_F(Tuning, SmcGainsOverV1KeepTheInversionInForce) {
  // isa::v1's SmcTuning has no inversion field: the service converts a v1 request with the
  // inversion in force, so retuning the gains does not reset it.
  current_.smc.inversion = control::GainInversionKind::kExact;
  isa_v1_TuningRequest v1{};
  v1.controller_kind = isa_v1_CONTROLLER_SLIDING_MODE;
  v1.demand_source = isa_v1_DEMAND_LINEAR_FILTER;
  v1.has_smc = true;
  v1.smc = {2.0 * M_PI * 40.0, 600.0, 1.5, 0.3};
  const TuningDecision d = decide_tuning(idl::to_v2(v1, isa_v2_INVERSION_EXACT), current_,
                                         service::State::kActive, model_, kLambdaMax);
  ASSERT_TRUE(d.verdict.accepted()) << d.verdict.reason;
  EXPECT_EQ(d.tuning.smc.eta_m_s3, 600.0);
  EXPECT_EQ(d.tuning.smc.inversion, control::GainInversionKind::kExact);
}

TEST_F(Tuning, EnumerationsOutOfRangeAreRejected) {
  request_.demand_source = static_cast<isa_v2_DemandSource>(7);
  const TuningDecision d =
      decide_tuning(request_, current_, service::State::kHold, model_, kLambdaMax);
  EXPECT_EQ(d.verdict.code, isa_v2_RESULT_REJECTED_INVALID);
  EXPECT_NE(d.verdict.reason.find("demand_source = 7"), std::string::npos) << d.verdict.reason;
}

// Issue 10 item 21: lambda beyond lambda_max needs the override, then warns; at the limit
// and below it needs nothing.
TEST_F(Tuning, LambdaBeyondLambdaMaxNeedsTheOverrideAndWarns) {
  request_.has_smc = true;
  to_idl(current_.smc, request_.smc);
  request_.smc.lambda_rad_s = 2.0 * 3.14159265358979323846 * 150.0;
  TuningDecision d = decide_tuning(request_, current_, service::State::kActive, model_, kLambdaMax);
  EXPECT_EQ(d.verdict.code, isa_v2_RESULT_REJECTED_INVALID);
  EXPECT_EQ(d.verdict.reason,
            "smc.lambda_rad_s = 942.4777960769379 (2 pi 150 Hz) is beyond lambda_max_rad_s = "
            "314.1592653589793 (2 pi 50 Hz): set allow_beyond_lambda_max to stage it anyway");
  request_.allow_beyond_lambda_max = true;
  d = decide_tuning(request_, current_, service::State::kActive, model_, kLambdaMax);
  EXPECT_EQ(d.verdict.code, isa_v2_RESULT_ACCEPTED) << d.verdict.reason;
  EXPECT_NE(d.verdict.reason.find("warning: smc.lambda_rad_s = 942.4"), std::string::npos);
  EXPECT_NE(tuning_warning(d.tuning, kLambdaMax), "");
  request_.allow_beyond_lambda_max = false;
  request_.smc.lambda_rad_s = kLambdaMax;
  d = decide_tuning(request_, current_, service::State::kActive, model_, kLambdaMax);
  EXPECT_EQ(d.verdict.code, isa_v2_RESULT_ACCEPTED) << d.verdict.reason;
  EXPECT_EQ(d.verdict.reason, "tuning staged");
  EXPECT_EQ(tuning_warning(d.tuning, kLambdaMax), "");
}

}  // namespace
}  // namespace isa::daemon
