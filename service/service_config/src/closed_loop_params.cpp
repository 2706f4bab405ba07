#include "isa/service/closed_loop_params.hpp"

#include <cmath>

namespace isa::service {

loop::ClosedLoopParams closed_loop_params(const ActuatorConfig& config, const RtOptions& rt) {
  loop::ClosedLoopParams params;
  params.period_s = rt.period_s;
  params.device = config.plant;
  params.tuning.controller = config.tuning.controller;
  params.tuning.demand_source = config.tuning.demand_source;
  params.tuning.smc = config.tuning.smc;
  params.tuning.linear = config.tuning.linear;
  params.pipeline.motion.soft_limits = config.soft_limits;
  params.pipeline.motion.stop_deceleration_m_s2 = config.supervision.stop_deceleration_m_s2;
  params.supervision = config.supervision;
  params.safe_state = config.safe_state;
  params.link = config.backend_link;
  // The simulated plant waits for the loop; a device does not (RtOptions::max_stall_s).
  if (config.backend != BackendKind::kSimulated)
    params.max_stall_ns = std::llround(rt.max_stall_s * 1e9);
  return params;
}

}  // namespace isa::service
