# isa-record: the logging client.
