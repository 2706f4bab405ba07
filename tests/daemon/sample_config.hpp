// The shipped service configuration for DDS-free daemon tests: the sample file with the
// project's plant parameter file, optionally edited.
#pragma once

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace isa::daemon::testing {

// The sample configuration's text with `pattern` replaced by `replacement` (none: as it is).
inline std::string sample_config_text(const std::string& pattern = {},
                                      const std::string& replacement = {}) {
  std::ifstream in(std::string(ISA_SOURCE_DIR) + "/service/service_config/isa-service.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  if (!pattern.empty()) yaml = std::regex_replace(yaml, std::regex(pattern), replacement);
  return std::regex_replace(
      yaml, std::regex("plant_parameters: default"),
      "plant_parameters: " + std::string(ISA_SOURCE_DIR) + "/plant/config/isa-plant.yaml");
}

}  // namespace isa::daemon::testing
