// The text of the ConfigError a parameter set's validate() throws ("" if it is valid).
#pragma once

#include <string>

#include "isa/config/field_visitor.hpp"

namespace isa::control::testing {

template <class Params>
std::string validation_message(const Params& params) {
  try {
    params.validate();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace isa::control::testing
