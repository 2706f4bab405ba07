// A short human-readable text in a fixed buffer, built without allocating (std::to_chars),
// for the reason of a fault found in the real-time loop. RT-safe. Text beyond the capacity
// is cut off.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace isa::supervision {

// Whole numbers in a reason, in full ("12000") and in hex ("0x24", for status words).
struct Integer {
  std::int64_t value;
};
struct Hex {
  std::uint64_t value;
};

class ReasonText {
 public:
  static constexpr std::size_t kCapacity = 96;  // a line of a log or a Status reason

  ReasonText& operator<<(std::string_view text);
  // `value` with up to 4 significant digits ("5.3", "0.002", "1.2e+05").
  ReasonText& operator<<(double value);
  ReasonText& operator<<(Integer value);
  ReasonText& operator<<(Hex value);

  void clear() { length_ = 0; }
  std::string_view view() const { return {buffer_.data(), length_}; }

 private:
  std::array<char, kCapacity> buffer_{};
  std::size_t length_ = 0;
};

}  // namespace isa::supervision
