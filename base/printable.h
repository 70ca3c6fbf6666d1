#pragma once
// Text taken from the input (a token, a line, a name, an override) made fit for a one-line
// error message: valid UTF-8 without control bytes, at most `max_length` bytes of it kept
// ("..." marks the cut). Control bytes (newlines, escape sequences, NUL) and bytes that are not
// part of a well-formed UTF-8 sequence are written as \xNN. The fuzzers found readers that
// echoed such bytes or whole 60 kB lines into their messages (docs/developing.md#fuzzing).
#include <cstddef>
#include <string>
#include <string_view>

namespace roche {

/// Length of the well-formed UTF-8 sequence that starts at text[i] (1 for ASCII), 0 if the
/// bytes there are not one (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
inline std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  const std::size_t n = c < 0x80                ? 1
                        : c >= 0xc2 && c < 0xe0 ? 2
                        : c >= 0xe0 && c < 0xf0 ? 3
                        : c >= 0xf0 && c < 0xf5 ? 4
                                                : 0;
  if (n == 0 || i + n > text.size())
    return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((byte(i + k) & 0xc0) != 0x80)
      return 0;
  if ((c == 0xe0 && byte(i + 1) < 0xa0) || (c == 0xed && byte(i + 1) >= 0xa0) ||
      (c == 0xf0 && byte(i + 1) < 0x90) || (c == 0xf4 && byte(i + 1) >= 0x90))
    return 0;
  return n;
}

inline std::string printable(std::string_view text, std::size_t max_length = 60) {
  static const char hex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (out.size() >= max_length) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0 || c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xf];
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

} // namespace roche
