#pragma once
// Internal: a fast line/token scanner for the text shape readers (std::from_chars, no locale).
#include "base/errors.h"
#include "base/printable.h"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

namespace roche::mesh::detail {

class TextScanner {
public:
  TextScanner(const std::string &text, const std::string &name)
      : text_(text)
      , name_(name) {}
  TextScanner(std::string &&, const std::string &) = delete; // keeps a view: no temporaries

  /// Advance to the next line; false at the end of the text.
  bool next_line() {
    if (position_ >= text_.size())
      return false;
    const std::size_t end = text_.find('\n', position_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line_ = text_.substr(position_, stop - position_);
    if (!line_.empty() && line_.back() == '\r')
      line_.remove_suffix(1);
    // Comments run to the end of the line.
    if (const std::size_t hash = line_.find('#'); hash != std::string_view::npos)
      line_ = line_.substr(0, hash);
    position_ = stop + 1;
    ++line_number_;
    cursor_ = 0;
    return true;
  }

  /// Next whitespace-separated token of the current line ("" at its end).
  std::string_view token() {
    while (cursor_ < line_.size() && is_space(line_[cursor_]))
      ++cursor_;
    const std::size_t begin = cursor_;
    while (cursor_ < line_.size() && !is_space(line_[cursor_]))
      ++cursor_;
    return line_.substr(begin, cursor_ - begin);
  }

  /// True when only whitespace remains on the line.
  bool at_line_end() {
    while (cursor_ < line_.size() && is_space(line_[cursor_]))
      ++cursor_;
    return cursor_ >= line_.size();
  }

  /// Parse a coordinate; throws InputError naming the line for non-numbers and NaN/inf.
  double coordinate(const char *what) {
    const std::string_view t = token();
    if (t.empty())
      fail(std::string("missing ") + what + " (truncated line?)");
    double value = 0;
    const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (error != std::errc() || end != t.data() + t.size()) {
      // from_chars rejects a leading '+'; accept it as the C locale does.
      if (t.size() > 1 && t[0] == '+') {
        const auto [end2, error2] = std::from_chars(t.data() + 1, t.data() + t.size(), value);
        if (error2 == std::errc() && end2 == t.data() + t.size())
          return check_finite(value, what, t);
      }
      fail(std::string("cannot read ") + what + " from '" + printable(t) + "'");
    }
    return check_finite(value, what, t);
  }

  /// Parse a (possibly negative) integer token.
  long integer(std::string_view t, const char *what) {
    long value = 0;
    const char *begin = t.data() + (t.size() > 1 && t[0] == '+' ? 1 : 0);
    const auto [end, error] = std::from_chars(begin, t.data() + t.size(), value);
    if (t.empty() || error != std::errc() || end != t.data() + t.size())
      fail(std::string("cannot read ") + what + " from '" + printable(t) + "'");
    return value;
  }

  [[noreturn]] void fail(const std::string &message) const {
    throw InputError(name_ + ":" + std::to_string(line_number_) + ": " + message);
  }

  std::size_t line_number() const { return line_number_; }
  std::string_view line() const { return line_; }
  const std::string &name() const { return name_; }

private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  }
  double check_finite(double value, const char *what, std::string_view t) const {
    if (!std::isfinite(value))
      fail(std::string("non-finite ") + what + " '" + printable(t) + "'");
    return value;
  }

  std::string_view text_;
  std::string name_;
  std::string_view line_;
  std::size_t position_ = 0, cursor_ = 0, line_number_ = 0;
};

} // namespace roche::mesh::detail
