// One CSV row per Telemetry sample (idl/isa_v2.idl, isa::v2::Telemetry): the column table, the
// header row and the row formatter.
//
// Column convention: "name [unit]", where name is the IDL field name without its unit suffix
// (piston_position_m -> "piston_position [m]") and unit is SI, or one of: "-" (dimensionless
// ratio), "count", "id", "enum" and "bits" (their meanings are in the legend lines of the
// file's header block, see provenance.hpp). Doubles are written shortest-round-trip
// (std::to_chars): parsing a cell gives back the exact double that was sent.
//
// Not real-time, but format_row() allocates nothing: it fills a fixed buffer.
#pragma once

#include <array>
#include <charconv>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "isa/idl/types.hpp"

namespace isa::record {

// A CSV row built in a fixed buffer, so that a row reaches the file whole, in one piece.
class RowBuilder {
 public:
  // 33 columns of at most 24 characters (the longest shortest-round-trip double) + commas.
  static constexpr std::size_t kCapacity = 1024;

  template <class V>
  void add(V value) {
    if (size_ > 0) buffer_[size_++] = ',';
    char* const begin = buffer_.data() + size_;
    char* const end = buffer_.data() + kCapacity - 1;  // room for the final '\n'
    std::to_chars_result result{};
    if constexpr (std::is_floating_point_v<V>) {
      result = std::to_chars(begin, end, static_cast<double>(value));
    } else if constexpr (std::is_enum_v<V>) {
      result = std::to_chars(begin, end, static_cast<long long>(value));
    } else {
      result = std::to_chars(begin, end, value);
    }
    size_ = static_cast<std::size_t>(result.ptr - buffer_.data());
  }
  // The row with its terminating newline.
  std::string_view finish() {
    buffer_[size_++] = '\n';
    return {buffer_.data(), size_};
  }
  void clear() { size_ = 0; }

 private:
  std::array<char, kCapacity> buffer_{};
  std::size_t size_ = 0;
};

struct Column {
  const char* name;  // IDL field name without its unit suffix
  const char* unit;
  void (*append)(const isa_v2_Telemetry& sample, RowBuilder& row);
};

// Every Telemetry field, in IDL order.
std::span<const Column> columns();

// "actuator_id [id],sequence_number [count],...\n"
std::string header_row();

// The sample as one row (with '\n'), valid until the builder is reused. Allocates nothing.
std::string_view format_row(const isa_v2_Telemetry& sample, RowBuilder& row);

}  // namespace isa::record
