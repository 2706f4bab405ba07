# isa-record tests.
