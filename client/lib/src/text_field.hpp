// A bounded IDL string (char[N+1], NUL-terminated by the sender, or not: never trusted) as text.
#pragma once

#include <cstring>
#include <string>
#include <string_view>

namespace isa::client {

template <std::size_t N>
std::string text_of(const char (&field)[N]) {
  return std::string(field, strnlen(field, N));
}

// Copies `text` into a bounded IDL string, cut to fit, always terminated.
template <std::size_t N>
void copy_text(char (&field)[N], std::string_view text) {
  const std::size_t n = std::min(text.size(), N - 1);
  std::memcpy(field, text.data(), n);
  field[n] = '\0';
}

}  // namespace isa::client
