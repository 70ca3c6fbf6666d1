#include "app/json.h"

#include "base/errors.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace roche::app {

namespace {

bool is_scalar(const Json &value) {
  return !value.is_array() && !value.is_object();
}

// Ten significant digits: what every Roche JSON file has carried (enough for the tolerances
// the results are computed to, and the digits do not churn between builds).
void append_number(std::string &out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  out += buffer;
}

void append(std::string &out, const Json &value, int depth) {
  constexpr int indent = 2;
  const std::string pad(static_cast<std::size_t>(indent * (depth + 1)), ' ');
  const std::string close_pad(static_cast<std::size_t>(indent * depth), ' ');
  switch (value.type()) {
  case Json::value_t::number_float:
    append_number(out, value.get<double>());
    break;
  case Json::value_t::number_integer:
  case Json::value_t::number_unsigned:
    append_number(out, value.get<double>());
    break;
  case Json::value_t::string:
    out += value.dump(-1, ' ', false, Json::error_handler_t::replace);
    break;
  case Json::value_t::array: {
    // Short arrays of scalars stay on one line: (a, b, c) triples read better that way.
    bool scalars = value.size() <= 8;
    for (const auto &v : value)
      scalars = scalars && is_scalar(v);
    out += '[';
    bool first = true;
    for (const auto &v : value) {
      if (!first)
        out += scalars ? ", " : ",";
      first = false;
      if (!scalars)
        out += "\n" + pad;
      append(out, v, depth + 1);
    }
    if (!scalars && !value.empty())
      out += "\n" + close_pad;
    out += ']';
    break;
  }
  case Json::value_t::object: {
    out += '{';
    bool first = true;
    for (const auto &[key, v] : value.items()) {
      if (!first)
        out += ',';
      first = false;
      out += "\n" + pad + Json(key).dump(-1, ' ', false, Json::error_handler_t::replace) + ": ";
      append(out, v, depth + 1);
    }
    if (!value.empty())
      out += "\n" + close_pad;
    out += '}';
    break;
  }
  default: // null, boolean, discarded
    out += value.is_boolean() ? (value.get<bool>() ? "true" : "false") : "null";
    break;
  }
}

/// Depth first, in file order: the first value under `key` that `accept` takes.
template <typename Accept>
const Json *find_first(const Json &document, const std::string &key, const Accept &accept) {
  if (document.is_object()) {
    for (const auto &[k, v] : document.items()) {
      if (k == key && accept(v))
        return &v;
      if (const Json *inner = find_first(v, key, accept))
        return inner;
    }
  } else if (document.is_array()) {
    for (const auto &v : document)
      if (const Json *inner = find_first(v, key, accept))
        return inner;
  }
  return nullptr;
}

} // namespace

std::string to_text(const Json &value) {
  std::string out;
  append(out, value, 0);
  out += '\n';
  return out;
}

void write_file_atomically(const std::filesystem::path &path, const std::string &text) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out)
      throw InputError("cannot write " + temporary.string());
    out << text;
    if (!out.flush())
      throw InputError("cannot write " + temporary.string());
  }
  std::filesystem::rename(temporary, path);
}

void write_json_file(const std::filesystem::path &path, const Json &value) {
  write_file_atomically(path, to_text(value));
}

Json read_json_file(const std::filesystem::path &path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Json();
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos)
    return Json();
  try {
    return Json::parse(text.str());
  } catch (const Json::parse_error &error) {
    throw InputError(path.string() + ": not valid JSON (" + error.what() + ")");
  }
}

std::optional<double> find_number(const Json &document, const std::string &key) {
  const Json *v = find_first(document, key, [](const Json &j) { return j.is_number(); });
  return v ? std::optional<double>(v->get<double>()) : std::nullopt;
}

std::optional<std::pair<std::optional<double>, double>> find_bracket(const Json &document,
                                                                     const std::string &key) {
  const Json *v = find_first(document, key, [](const Json &j) {
    return j.is_array() && j.size() == 2 && (j[0].is_number() || j[0].is_null()) &&
           j[1].is_number();
  });
  if (!v)
    return std::nullopt;
  const std::optional<double> first =
      (*v)[0].is_null() ? std::nullopt : std::optional<double>((*v)[0].get<double>());
  return std::make_pair(first, (*v)[1].get<double>());
}

} // namespace roche::app
