// safe_action for every configured SafeState and every fault class, and the retract command.
#include "isa/supervision/safe_action.hpp"

#include <gtest/gtest.h>

#include <iterator>
#include <string>

#include "isa/plant/simulated_plant.hpp"

namespace isa::supervision {
namespace {

using service::bit;
using service::Fault;

// Each fault class and whether a position loop can still hold through it.
struct FaultCase {
  Fault fault;
  bool loop_usable;
};
constexpr FaultCase kFaults[] = {
    {Fault::kFollowingError, true},    {Fault::kSupplyPressureLoss, true},
    {Fault::kPositionSensor, false},   {Fault::kSpoolSensor, false},
    {Fault::kForceSensor, false},      {Fault::kPressureSensor, false},
    {Fault::kHardStrokeLimit, false},  {Fault::kEstimatorDiverged, false},
    {Fault::kControllerOutput, false}, {Fault::kBackendLink, false},
    {Fault::kRtOverrun, false},        {Fault::kSustainedOscillation, false},
};
static_assert(std::size(kFaults) == static_cast<std::size_t>(service::kFaultCount),
              "every fault class");

TEST(SafeAction, EverySafeStateForEveryFaultClass) {
  for (const FaultCase& c : kFaults) {
    SCOPED_TRACE(std::string(service::fault_name(c.fault)));
    const service::FaultSet faults = bit(c.fault);
    EXPECT_EQ(safe_action(SafeState::kHold, faults),
              c.loop_usable ? SafeAction::kHoldPosition : SafeAction::kNullSpool);
    EXPECT_EQ(safe_action(SafeState::kNull, faults), SafeAction::kNullSpool);
    EXPECT_EQ(safe_action(SafeState::kRetract, faults), SafeAction::kRetract);
    // With a following error besides: an unusable loop still wins.
    EXPECT_EQ(safe_action(SafeState::kHold, faults | bit(Fault::kFollowingError)),
              c.loop_usable ? SafeAction::kHoldPosition : SafeAction::kNullSpool);
  }
  EXPECT_EQ(safe_action(SafeState::kHold, 0), SafeAction::kHoldPosition);
}

TEST(SafeAction, RetractCommandRetractsThePlant) {
  SupervisionLimits limits;
  limits.retract_spool_fraction = 0.05;
  const plant::PlantParams params = plant::default_plant_params();
  const double command = retract_spool_command_m(limits, params.valve);
  EXPECT_DOUBLE_EQ(command, -0.05 * 0.6e-3);
  // On the plant: from mid-stroke the piston moves towards the retracted stop (position 0).
  plant::SimulatedPlant plant(params, 0.05);
  plant.apply_valve_command(command);
  for (int i = 0; i < 2000; ++i) plant.advance();  // 0.2 s
  EXPECT_LT(plant.state()[plant::kPistonPosition], 0.05 - 1e-3);
}

}  // namespace
}  // namespace isa::supervision
