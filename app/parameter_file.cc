#include "app/parameter_file.h"

#include "app/json.h"
#include "base/errors.h"
#include "base/printable.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/patterns.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

namespace roche::app {

std::string one_line_message(const std::exception &error) {
  std::string text;
  if (const auto *deal = dynamic_cast<const dealii::ExceptionBase *>(&error)) {
    std::ostringstream info;
    deal->print_info(info);
    text = info.str();
  } else {
    text = error.what();
  }
  // Collapse the multi-line deal.II messages into one line.
  text = std::regex_replace(text, std::regex("[\\s]+"), " ");
  while (!text.empty() && text.back() == ' ')
    text.pop_back();
  while (!text.empty() && text.front() == ' ')
    text.erase(text.begin());
  // deal.II quotes the offending line or value in <...>: a long one is cut and control bytes
  // written as \xNN, so the message stays one short printable line (found by fuzzing,
  // docs/developing.md#fuzzing).
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t open = text.find('<', i);
    const std::size_t close = open == std::string::npos ? open : text.find('>', open + 1);
    if (close == std::string::npos) {
      out += printable(std::string_view(text).substr(i), text.size());
      break;
    }
    out += printable(std::string_view(text).substr(i, open + 1 - i), text.size());
    out += printable(std::string_view(text).substr(open + 1, close - open - 1), 100);
    out += '>';
    i = close + 1;
  }
  return out;
}

namespace {
void check_braced_values(const dealii::ParameterHandler &prm, const std::filesystem::path &file);

/// Find the first line of `file` that sets `entry`, for messages that deal.II gives without one.
int find_line(const std::filesystem::path &file, const std::string &entry) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(entry) != std::string::npos)
      return n;
  return 0;
}
} // namespace

void read_parameter_file(dealii::ParameterHandler &prm, const std::filesystem::path &file,
                         const std::vector<std::string> &overrides) {
  if (!std::filesystem::is_regular_file(file))
    throw InputError("cannot open parameter file '" + file.string() + "'");
  if (file.extension() != ".prm")
    throw InputError("parameter file '" + file.string() + "' must be a deal.II .prm file");
  // Read here, not by deal.II, so that an unreadable file says why and a UTF-8 byte-order mark
  // (written by some editors) is skipped rather than read as part of line 1.
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int error = errno;
    std::string reason = std::strerror(error);
    if (!reason.empty())
      reason[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(reason[0])));
    throw InputError("cannot read parameter file '" + file.string() + "': " + reason);
  }
  std::ostringstream content;
  content << in.rdbuf();
  std::string text = content.str();
  if (text.rfind("\xEF\xBB\xBF", 0) == 0)
    text.erase(0, 3);
  if (text.find('\0') != std::string::npos)
    throw InputError("parameter file '" + file.string() +
                     "' is not a text file (it holds a NUL byte)");
  std::istringstream stream(text);
  try {
    prm.parse_input(stream, file.string(), "", /*skip_undefined=*/false);
  } catch (const std::exception &error) {
    std::string message = one_line_message(error);
    // deal.II names the line for syntax errors; make sure the file is always named.
    if (message.find(file.string()) == std::string::npos)
      message = file.string() + ": " + message;
    // Pattern mismatches found by deal.II name the entry, not the line: add it.
    std::smatch m;
    if (message.find("Line") == std::string::npos &&
        std::regex_search(message, m, std::regex("entry named <([^>]*)>"))) {
      if (const int n = find_line(file, m[1].str()))
        message = file.string() + ":" + std::to_string(n) + ": " + message;
    }
    // A malformed `set` line: quote it, so the message names the parameter it meant to set.
    if (message.find("Invalid format") != std::string::npos &&
        std::regex_search(message, m, std::regex("Line <([0-9]+)>"))) {
      std::ifstream in(file);
      std::string line;
      for (int n = 1; std::getline(in, line); ++n)
        if (n == std::stoi(m[1].str())) {
          const auto b = line.find_first_not_of(" \t");
          message += " The line: '" +
                     printable(b == std::string::npos ? line : line.substr(b), 100) +
                     "' (expected: set <parameter> = <value>)";
          break;
        }
    }
    throw InputError(message);
  }
  check_braced_values(prm, file);
  for (const auto &assignment : overrides)
    apply_override(prm, assignment);
}

void apply_override(dealii::ParameterHandler &prm, const std::string &assignment,
                    const std::string &source) {
  const std::string label =
      (source.empty() ? std::string("--set") : source) + " '" + printable(assignment, 200) + "'";
  const auto equals = assignment.find('=');
  if (equals == std::string::npos)
    throw InputError(label + ": expected \"Section/Parameter=value\"");
  auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  const std::string path = trim(assignment.substr(0, equals));
  const std::string value = trim(assignment.substr(equals + 1));
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '/');)
    parts.push_back(trim(part));
  if (parts.size() < 2 || parts.back().empty())
    throw InputError(label + ": expected \"Section/Parameter=value\"");
  // Walk down through the subsections, checking each exists before entering it.
  std::size_t entered = 0;
  try {
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!prm.subsection_path_exists({parts[i]}))
        throw InputError(label + ": there is no section '" +
                         printable(path.substr(0, path.rfind('/')), 100) + "'");
      prm.enter_subsection(parts[i]);
      ++entered;
    }
    prm.set(parts.back(), value);
  } catch (const InputError &) {
    for (; entered > 0; --entered)
      prm.leave_subsection();
    throw;
  } catch (const std::exception &error) {
    for (; entered > 0; --entered)
      prm.leave_subsection();
    throw InputError(label + ": " + one_line_message(error));
  }
  for (; entered > 0; --entered)
    prm.leave_subsection();
}

namespace {

/// `text` with every byte that is not part of a well-formed UTF-8 sequence replaced by '?'.
std::string valid_utf8(std::string text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0)
      text[i] = '?';
    i += n == 0 ? 1 : n;
  }
  return text;
}

/// The declared parameters as deal.II writes them in JSON (name -> value, default_value,
/// documentation, pattern_description), in declaration order. deal.II copies the values as
/// they are: a value with bytes that are not UTF-8 made the JSON parser throw (an "internal
/// error" instead of the message; found by fuzzing, docs/developing.md#fuzzing).
Json parameter_tree(const dealii::ParameterHandler &prm) {
  std::stringstream json;
  prm.print_parameters(json, dealii::ParameterHandler::JSON |
                                 dealii::ParameterHandler::KeepDeclarationOrder);
  return Json::parse(valid_utf8(json.str()));
}

bool is_entry(const Json &node) {
  return node.is_object() && node.contains("default_value") && node.contains("pattern_description");
}

/// The allowed values of a pattern in words ("A floating point number v such that 0 <= v"),
/// without the machine limits deal.II prints for open ranges.
std::string allowed_values(const std::string &pattern_description) {
  std::string text = pattern_description;
  try {
    if (const auto pattern = dealii::Patterns::pattern_factory(pattern_description))
      text = pattern->description(dealii::Patterns::PatternBase::Text);
  } catch (...) {
    // Not a built-in pattern: keep deal.II's machine description.
  }
  const std::pair<std::string, std::string> replacements[] = {
      {"such that -MAX_DOUBLE <= v <= MAX_DOUBLE", "(any value)"},
      {"such that -2147483648 <= v <= 2147483647", "(any value)"},
      {" <= MAX_DOUBLE", ""},
      {"-MAX_DOUBLE <= ", ""},
      {" <= 2147483647", ""},
      {"-2147483648 <= ", ""},
      {"MAX_DOUBLE", "inf"}};
  for (const auto &[from, to] : replacements)
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  return text;
}

void print_comment(const std::string &text, const std::string &indent, std::ostream &out) {
  for (const auto &line : dealii::Utilities::break_text_into_lines(text, 96 - indent.size()))
    out << indent << "# " << line << "\n";
}

void print_section(const Json &section, const std::string &indent, std::ostream &out) {
  if (!section.is_object())
    return;
  std::size_t width = 0;
  for (const auto &[name, node] : section.items())
    if (is_entry(node))
      width = std::max(width, name.size());
  bool first = true;
  for (const auto &[name, node] : section.items()) {
    if (!first)
      out << "\n";
    first = false;
    if (is_entry(node)) {
      const std::string doc = node.value("documentation", std::string());
      if (!doc.empty())
        print_comment(doc, indent, out);
      print_comment("Allowed: " + allowed_values(node.at("pattern_description").get<std::string>()),
                    indent, out);
      out << indent << "set " << name << std::string(width - name.size(), ' ') << " = "
          << node.at("default_value").get<std::string>() << "\n";
    } else {
      out << indent << "subsection " << name << "\n";
      print_section(node, indent + "  ", out);
      out << indent << "end\n";
    }
  }
}

/// Every declared full name "Section/Subsection/Parameter".
void collect_names(const Json &section, const std::string &prefix,
                   std::vector<std::string> &names) {
  if (!section.is_object())
    return;
  for (const auto &[name, node] : section.items()) {
    if (is_entry(node))
      names.push_back(prefix + name);
    else
      collect_names(node, prefix + name + "/", names);
  }
}

std::string trim(const std::string &s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

void check_braced_values(const Json &section, const std::string &prefix,
                         const std::filesystem::path &file) {
  if (!section.is_object())
    return;
  for (const auto &[name, node] : section.items()) {
    if (!is_entry(node)) {
      check_braced_values(node, prefix + name + "/", file);
      continue;
    }
    const std::string value = node.value("value", std::string());
    if (value.find('{') == std::string::npos)
      continue;
    const std::string description = node.at("pattern_description").get<std::string>();
    std::unique_ptr<dealii::Patterns::PatternBase> pattern;
    try {
      pattern = dealii::Patterns::pattern_factory(description);
    } catch (...) {
      continue; // not a built-in pattern
    }
    if (!pattern || pattern->match(value))
      continue;
    const std::string full = prefix + name;
    const int line = parameter_line(file, full);
    throw InputError(file.string() + (line > 0 ? ":" + std::to_string(line) : std::string()) +
                     ": " + full + " = '" + printable(value, 100) +
                     "' is not allowed (allowed: " + allowed_values(description) + ")");
  }
}

/// deal.II does not match a value holding '{' against its pattern when it reads a file (it
/// keeps such values for its own {a|b} parameter loops), so `set Density (kg m-3) = 186{C1`
/// reached the sections' get_double() or std::stod and ended as an internal error. Those values
/// are checked here (found by fuzzing, docs/developing.md#fuzzing).
void check_braced_values(const dealii::ParameterHandler &prm, const std::filesystem::path &file) {
  check_braced_values(parameter_tree(prm), "", file);
}

} // namespace

int parameter_line(const std::filesystem::path &file, const std::string &name) {
  std::ifstream in(file);
  std::vector<std::string> path;
  int found = 0;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line.substr(0, line.find('#')));
    if (line.rfind("subsection ", 0) == 0) {
      path.push_back(trim(line.substr(11)));
    } else if (line == "end") {
      if (!path.empty())
        path.pop_back();
    } else if (line.rfind("set ", 0) == 0 && line.find('=') != std::string::npos) {
      std::string full;
      for (const auto &p : path)
        full += p + "/";
      full += trim(line.substr(4, line.find('=') - 4));
      if (full == name)
        found = n; // the last `set` wins, as in deal.II
    }
  }
  return found;
}

void print_parameter_listing(const dealii::ParameterHandler &prm, std::ostream &out) {
  out << "# Every parameter: its documentation (units in the name and the text), its allowed\n"
         "# values and its default (the `set` line). This listing is a valid parameter file.\n\n";
  print_section(parameter_tree(prm), "", out);
}

std::string locate_parameter_error(const dealii::ParameterHandler &prm,
                                   const std::filesystem::path &file,
                                   const std::vector<std::string> &overrides,
                                   const std::string &message_text) {
  // Values the sections quote come from the file: one short printable line (found by fuzzing).
  constexpr std::size_t max_length = 500;
  const std::string message = printable(message_text, max_length);
  std::vector<std::string> names;
  collect_names(parameter_tree(prm), "", names);
  std::string best;
  for (const auto &name : names)
    if (message.rfind(name, 0) == 0 && name.size() > best.size())
      best = name;
  if (best.empty())
    return message;
  // The last --set of this parameter decides its value.
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    const auto equals = it->find('=');
    if (equals == std::string::npos)
      continue;
    std::string path;
    std::stringstream ss(it->substr(0, equals));
    for (std::string part; std::getline(ss, part, '/');)
      path += (path.empty() ? "" : "/") + trim(part);
    if (path == best)
      return printable("--set '" + printable(*it, 200) + "': " + message, max_length);
  }
  if (const int line = parameter_line(file, best))
    return printable(file.string() + ":" + std::to_string(line) + ": " + message, max_length);
  return printable(file.string() + ": " + message + " (the default value)", max_length);
}

} // namespace roche::app
