#include "json.hpp"

#include <cmath>

namespace isactl {

Json number_or_null(double value) {
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

Json number_or_null(std::optional<double> value) {
  return value ? number_or_null(*value) : Json(nullptr);
}

std::string line_of(const Json& json) {
  return json.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace isactl
