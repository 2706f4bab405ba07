// Tuning requests (isa.idl TuningRequest). A request always names the controller kind and the
// demand source, so start from the tuning in force (Status) and change what you mean to.
#pragma once

#include "isa/idl/types.hpp"

namespace isa::client {

// The tuning in force as a request: same controller, demand source and gains, with has_smc
// and has_linear false (the active gains stay unless you set them).
isa_v2_TuningRequest tuning_from(const isa_v2_Status& status);

}  // namespace isa::client
