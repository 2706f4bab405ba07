#include "isa/supervision/reason_text.hpp"

#include <algorithm>
#include <charconv>

namespace isa::supervision {

ReasonText& ReasonText::operator<<(std::string_view text) {
  const std::size_t count = std::min(text.size(), kCapacity - length_);
  std::copy_n(text.data(), count, buffer_.data() + length_);
  length_ += count;
  return *this;
}

ReasonText& ReasonText::operator<<(double value) {
  char* const begin = buffer_.data() + length_;
  const auto result =
      std::to_chars(begin, buffer_.data() + kCapacity, value, std::chars_format::general, 4);
  if (result.ec == std::errc()) length_ = static_cast<std::size_t>(result.ptr - buffer_.data());
  return *this;
}

ReasonText& ReasonText::operator<<(Integer value) {
  const auto result =
      std::to_chars(buffer_.data() + length_, buffer_.data() + kCapacity, value.value);
  if (result.ec == std::errc()) length_ = static_cast<std::size_t>(result.ptr - buffer_.data());
  return *this;
}

ReasonText& ReasonText::operator<<(Hex value) {
  *this << "0x";
  const auto result =
      std::to_chars(buffer_.data() + length_, buffer_.data() + kCapacity, value.value, 16);
  if (result.ec == std::errc()) length_ = static_cast<std::size_t>(result.ptr - buffer_.data());
  return *this;
}

}  // namespace isa::supervision
