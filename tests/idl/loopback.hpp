// Test support: a private DDS domain on loopback for this test process. Call
// use_private_loopback_domain() before the first participant of the process is created.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "isa/idl/dds.hpp"

namespace isa::idl::test {

// Writes the single-host loopback configuration (unicast discovery on lo, see
// shared/notes/cyclonedds-0.10.md) to `path`; throws if it cannot.
void write_loopback_config(const std::string& path);

// Writes the loopback configuration to a temporary file, points CYCLONEDDS_URI at it, and
// returns a domain id derived from the process id, so parallel test processes do not meet.
dds_domainid_t use_private_loopback_domain();

inline constexpr dds_duration_t kTimeout_ns = DDS_SECS(5);

// Blocks on a waitset until `reader` holds a sample (valid or not); false on timeout.
bool wait_for_data(const Participant& participant, dds_entity_t reader, dds_duration_t timeout_ns);

}  // namespace isa::idl::test
