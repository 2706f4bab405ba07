// The plant parameter set's one description (names, units, ranges), and loading/validation.
// Not real-time.
#pragma once

#include <string>

#include "isa/config/field_visitor.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::plant {

// Visits every field of the parameter set, section by section, with its allowed range.
void describe(PlantParams& params, config::FieldVisitor& visitor);

// Throws config::ConfigError naming each field, value and range that is wrong, including
// cross-field rules (e.g. overlap < leakage breakpoint < dual-gain breakpoint < spool range).
void validate(const PlantParams& params);

// Loads and validates a parameter file (see plant/config/isa-plant.yaml).
PlantParams load_plant_params(const std::string& path);

// Path of the default parameter file: $ISA_PLANT_PARAMS if set, else the installed or
// source-tree copy.
std::string default_plant_param_path();

}  // namespace isa::plant
