#include "isa/supervision/safe_action.hpp"

namespace isa::supervision {

SafeAction safe_action(SafeState configured, service::FaultSet faults) {
  switch (configured) {
    case SafeState::kHold:
      return (faults & kLoopUnusableFaults) != 0 ? SafeAction::kNullSpool
                                                 : SafeAction::kHoldPosition;
    case SafeState::kRetract:
      return SafeAction::kRetract;
    case SafeState::kNull:
      break;
  }
  return SafeAction::kNullSpool;
}

double retract_spool_command_m(const SupervisionLimits& limits,
                               const plant::ServovalveParams& valve) {
  return -limits.retract_spool_fraction * valve.spool_range_m;
}

}  // namespace isa::supervision
