// The little JSON isactl prints (--json): objects built key by key, in order.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace isactl {

// A JSON string literal, escaped.
std::string json_text(std::string_view text);
// A JSON number (17 significant digits); NaN and Inf, which JSON lacks, as null.
std::string json_number(double value);
std::string json_array(const std::vector<std::string>& elements);

class JsonObject {
 public:
  JsonObject& text(std::string_view key, std::string_view value);
  JsonObject& number(std::string_view key, double value);
  JsonObject& number(std::string_view key, std::optional<double> value);  // nullopt: null
  JsonObject& integer(std::string_view key, std::int64_t value);
  JsonObject& unsigned_integer(std::string_view key, std::uint64_t value);
  JsonObject& boolean(std::string_view key, bool value);
  JsonObject& raw(std::string_view key, std::string_view json);  // an object or array
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

}  // namespace isactl
