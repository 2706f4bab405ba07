// Writing the IDL's bounded strings (char[N+1] in Cyclone's C types): one helper for the
// service and the clients. Reading them: isa::client::text_of.
#pragma once

#include <algorithm>
#include <cstring>
#include <string_view>

namespace isa::idl {

// Copies `text` into a bounded IDL string, cut to fit, always terminated. RT-safe.
template <std::size_t N>
void copy_text(char (&field)[N], std::string_view text) {
  const std::size_t n = std::min(text.size(), N - 1);
  std::memcpy(field, text.data(), n);
  field[n] = '\0';
}

}  // namespace isa::idl
