#include "base/input_key.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace roche {

namespace {

std::vector<std::pair<std::string, std::string>> entries(const std::string &key) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(key);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos)
      out.emplace_back(line, "");
    else
      out.emplace_back(line.substr(0, eq), line.substr(eq + 3));
  }
  return out;
}

std::string trim(const std::string &s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos)
    return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

} // namespace

void InputKey::add(const std::string &name, const std::string &value) {
  std::string v = value;
  for (auto &c : v)
    if (c == '\n' || c == '\r')
      c = ' ';
  text_ += name + " = " + v + "\n";
}

std::optional<KeyDifference> first_key_difference(const std::string &here,
                                                  const std::string &there) {
  if (here == there)
    return std::nullopt;
  const auto a = entries(here), b = entries(there);
  // Walk both in order; an input present in one key only counts as a difference at its place.
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (i < a.size() && j < b.size() && a[i].first == b[j].first) {
      if (a[i].second != b[j].second)
        return KeyDifference{a[i].first, a[i].second, b[j].second};
      ++i, ++j;
      continue;
    }
    // Names differ: is a[i] further on in b (then b[j] is missing here), or absent from b?
    bool a_in_b = false;
    for (std::size_t k = j; k < b.size() && !a_in_b; ++k)
      a_in_b = b[k].first == (i < a.size() ? a[i].first : std::string());
    if (i < a.size() && !a_in_b)
      return KeyDifference{a[i].first, a[i].second, "(absent)"};
    return KeyDifference{b[j].first, "(absent)", b[j].second};
  }
  return KeyDifference{"(the key's layout)", "", ""};
}

std::string canonical_value(const std::string &value) {
  const std::string t = trim(value);
  if (t.empty())
    return t;
  const char *begin = t.c_str();
  char *end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (end != begin + t.size() || errno == ERANGE)
    return t;
  char buffer[40];
  // Whole numbers as such ("40", not "4e+01"); others in the fewest digits that read back.
  if (x == std::floor(x) && std::fabs(x) < 1e15) {
    std::snprintf(buffer, sizeof(buffer), "%.0f", x == 0 ? 0.0 : x);
    return buffer;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, x);
    if (std::strtod(buffer, nullptr) == x)
      break;
  }
  return buffer;
}

} // namespace roche
