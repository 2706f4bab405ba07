# isa::supervision: fault monitors, the backend link check and the safe state.
isa_add_library(supervision
  SOURCES src/fault_monitor.cpp src/fault_reason.cpp src/channel_check.cpp src/safe_action.cpp
          src/reason_text.cpp src/oscillation_check.cpp src/supervision_limits.cpp
          src/link_check.cpp
  LINK isa::config isa::state_machine isa::plant isa::control)
