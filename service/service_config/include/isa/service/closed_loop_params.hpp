// An actuator of the configuration file as the closed loop's parameters (the daemon and
// isa-bench build their loops from the same file this way).
#pragma once

#include "isa/loop/closed_loop.hpp"
#include "isa/service/service_config.hpp"

namespace isa::service {

loop::ClosedLoopParams closed_loop_params(const ActuatorConfig& config, const RtOptions& rt);

}  // namespace isa::service
