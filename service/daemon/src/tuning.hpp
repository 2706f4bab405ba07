// Tuning over the network: a TuningRequest checked against its ranges and the actuator's
// state, and turned into the value the RT thread applies (the linear design included, so
// the RT thread never designs).
//
// Rules (design.md): the controller kind changes only in DISABLED or HOLD; the demand
// source and the gains change at any time (the shaper and the controllers switch and slew
// bumplessly at a cycle boundary).
// Not RT: validation allocates (the reasons).
#pragma once

#include <cstdint>
#include <string>

#include "command_gate.hpp"
#include "isa/control/controller_selector.hpp"
#include "isa/control/demand_shaper.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/smc_tuning.hpp"
#include "isa/idl/types.hpp"
#include "isa/loop/active_tuning.hpp"
#include "isa/service/state_machine.hpp"

namespace isa::daemon {

using loop::ActiveTuning;

struct TuningDecision {
  Verdict verdict;
  ActiveTuning tuning;  // the new tuning when accepted
};

// `current`: the tuning in force; `state`: the actuator's state now; `lambda_max_rad_s`: the
// configured limit a lambda beyond needs request.allow_beyond_lambda_max for.
TuningDecision decide_tuning(const isa_v2_TuningRequest& request, const ActiveTuning& current,
                             service::State state, const control::NominalModel& model,
                             double lambda_max_rad_s);

// The warning while `tuning` goes beyond `lambda_max_rad_s` (Status.tuning_warning); empty
// when it does not.
std::string tuning_warning(const ActiveTuning& tuning, double lambda_max_rad_s);

void to_idl(const control::SmcTuning& in, isa_v2_SmcTuning& out);
void to_idl(const control::LinearTuning& in, isa_v2_LinearTuning& out);

}  // namespace isa::daemon
