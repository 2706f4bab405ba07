#include "loopback.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace isa::idl::test {

void write_loopback_config(const std::string& path) {
  // The one loopback configuration of the project (idl/config), copied so a test may remove
  // its own file.
  std::ifstream source(ISA_SOURCE_DIR "/idl/config/cyclonedds-loopback.xml");
  if (!source) throw std::runtime_error("cannot read idl/config/cyclonedds-loopback.xml");
  std::ofstream file(path);
  file << source.rdbuf();
  if (!file) throw std::runtime_error("cannot write " + path);
}

dds_domainid_t use_private_loopback_domain() {
  const std::string path = "/tmp/isa-idl-test-" + std::to_string(getpid()) + ".xml";
  write_loopback_config(path);
  const std::string uri = "file://" + path;
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  // Cyclone reads the file when the domain is created; a file left in /tmp is harmless, but
  // tidy up at exit.
  static std::string to_remove;
  to_remove = path;
  std::atexit([] { std::remove(to_remove.c_str()); });
  // Domain ids 1..200 (Cyclone maps domain d to ports 7400 + 250 d: 0..232 are valid).
  return static_cast<dds_domainid_t>(1 + getpid() % 200);
}

bool wait_for_data(const Participant& participant, dds_entity_t reader, dds_duration_t timeout_ns) {
  WaitSet waitset(participant);
  const dds_entity_t condition =
      check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition");
  waitset.attach(condition, 1);
  const dds_return_t rc = waitset.wait(timeout_ns);
  dds_delete(condition);
  return rc > 0;
}

}  // namespace isa::idl::test
