// Who a client is on the domain: a random non-zero 64-bit client_id per run (isa.idl
// OwnershipRequest) and a name for people, "<program>@<host>:<pid>".
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace isa::client {

// From std::random_device; never 0 (0 means "nobody" in OwnershipStatus and Status).
std::uint64_t random_client_id();

// "<program>@<host>:<pid>", cut to the 64 characters OwnershipRequest.client_name holds.
std::string default_client_name(std::string_view program);

}  // namespace isa::client
