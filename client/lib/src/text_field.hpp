// Bounded IDL strings: reading them is isa::client::text_of (text.hpp); writing them here.
#pragma once

#include <algorithm>
#include <cstring>
#include <string_view>

#include "isa/client/text.hpp"

namespace isa::client {

// Copies `text` into a bounded IDL string, cut to fit, always terminated.
template <std::size_t N>
void copy_text(char (&field)[N], std::string_view text) {
  const std::size_t n = std::min(text.size(), N - 1);
  std::memcpy(field, text.data(), n);
  field[n] = '\0';
}

}  // namespace isa::client
