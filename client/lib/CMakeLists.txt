# isa::client: the C++ client library (DDS and the IDL only): a Client on a domain, actuator
# discovery, ownership, state/motion/tuning requests with their results, a setpoint stream
# and a telemetry subscription. isactl and isa-record are built on it.
isa_add_library(client
  SOURCES
    src/all_stop.cpp
    src/client.cpp
    src/errors.cpp
    src/identity.cpp
    src/motion.cpp
    src/ownership.cpp
    src/reader_wait.cpp
    src/setpoint_stream.cpp
    src/telemetry_subscription.cpp
    src/text.cpp
    src/tuning.cpp
  LINK isa::idl)
