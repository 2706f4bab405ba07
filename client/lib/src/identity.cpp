#include "isa/client/identity.hpp"

#include <unistd.h>

#include <random>

namespace isa::client {

namespace {
constexpr std::size_t kMaxNameLength = 64;  // isa.idl: OwnershipRequest.client_name string<64>
}

std::uint64_t random_client_id() {
  std::random_device device;
  std::uint64_t id = 0;
  while (id == 0) id = (static_cast<std::uint64_t>(device()) << 32) | device();
  return id;
}

std::string default_client_name(std::string_view program) {
  char host[256] = "unknown-host";
  gethostname(host, sizeof host - 1);
  std::string name = std::string(program) + "@" + host + ":" + std::to_string(getpid());
  if (name.size() > kMaxNameLength) name.resize(kMaxNameLength);
  return name;
}

}  // namespace isa::client
