// The JSON isactl prints (--json), built with nlohmann-json: objects keep their keys in the
// order they were set (ordered_json), one object per line.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace isactl {

using Json = nlohmann::ordered_json;

// A number, or null where JSON has none (NaN, inf) or nothing was measured (nullopt).
Json number_or_null(double value);
Json number_or_null(std::optional<double> value);

// One line of compact JSON; text that is not UTF-8 (a bounded IDL string cut mid-character)
// is replaced, never thrown on.
std::string line_of(const Json& json);

}  // namespace isactl
