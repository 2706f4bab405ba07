# isa::supervision: fault monitors and the safe state.
