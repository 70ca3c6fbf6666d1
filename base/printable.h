#pragma once
// Text taken from the input (a token, a line, a name, an override) made fit for a one-line
// error message: control bytes (newlines, escape sequences, NUL) written as \xNN, and at most
// `max_length` bytes of it kept ("..." marks the cut). The fuzzers found readers that echoed
// such bytes or whole 60 kB lines into their messages (docs/developing.md#fuzzing).
#include <cstddef>
#include <string>
#include <string_view>

namespace roche {

inline std::string printable(std::string_view text, std::size_t max_length = 60) {
  static const char hex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max_length) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xf];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

} // namespace roche
