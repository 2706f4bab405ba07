#include "isa/sim/parallel.hpp"

#include <cstdlib>
#include <string>

namespace isa::sim {

int default_worker_count() {
  int workers = 2;
  if (const char* env = std::getenv("ISA_SIM_WORKERS")) {
    try {
      workers = std::max(1, std::stoi(env));
    } catch (...) {
      workers = 2;
    }
  }
  const unsigned hw = std::thread::hardware_concurrency();
  if (hw > 0 && static_cast<unsigned>(workers) > hw) workers = static_cast<int>(hw);
  return workers;
}

}  // namespace isa::sim
