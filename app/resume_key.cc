#include "app/resume_key.h"

#include "base/errors.h"
#include "base/input_key.h"

#include <algorithm>
#include <iostream>
#include <sstream>

namespace roche::app {

namespace {

std::string trim(const std::string &s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos)
    return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

bool is_excluded(const std::string &name, const std::vector<std::string> &excluded) {
  return std::any_of(excluded.begin(), excluded.end(), [&](const std::string &e) {
    return name == e || name.compare(0, e.size() + 1, e + "/") == 0;
  });
}

} // namespace

std::string case_input_key(const dealii::ParameterHandler &prm,
                           const std::vector<std::string> &excluded) {
  // The parameter handler's own text form (all entries, declaration order, no comments) read
  // back line by line: "subsection X", "set Name = value", "end".
  std::ostringstream text;
  prm.print_parameters(text, dealii::ParameterHandler::OutputStyle(
                                 dealii::ParameterHandler::PRM | dealii::ParameterHandler::Short |
                                 dealii::ParameterHandler::KeepDeclarationOrder));
  std::istringstream in(text.str());
  std::vector<std::string> sections;
  InputKey key;
  for (std::string raw; std::getline(in, raw);) {
    const std::string line = trim(raw);
    if (line.compare(0, 11, "subsection ") == 0)
      sections.push_back(trim(line.substr(11)));
    else if (line == "end" && !sections.empty())
      sections.pop_back();
    else if (line.compare(0, 4, "set ") == 0) {
      const auto eq = line.find('=');
      std::string name;
      for (const auto &s : sections)
        name += s + "/";
      name += trim(line.substr(4, eq == std::string::npos ? std::string::npos : eq - 4));
      const std::string value = eq == std::string::npos ? "" : line.substr(eq + 1);
      if (!is_excluded(name, excluded))
        key.add(name, canonical_value(value));
    }
  }
  return key.text();
}

std::string dem_input_key(const dealii::ParameterHandler &prm) {
  InputKey version;
  version.add("Roche version", code_version());
  return case_input_key(prm, {"Output", "Mesh", "Solver", "Orbit", "Accuracy", "Loads",
                              "DEM/Maximum orbits", "DEM/Wall-clock limit (h)",
                              "DEM/Checkpoint interval (min)", "DEM/Threads", "DEM/Pile file"}) +
         version.text();
}

std::string code_version() {
#ifdef ROCHE_VERSION
  return ROCHE_VERSION;
#else
  return "unknown";
#endif
}

void check_resume_key(const std::string &here, const std::string &in_checkpoint,
                      const std::filesystem::path &file, bool force) {
  const auto difference = first_key_difference(here, in_checkpoint);
  if (!difference)
    return;
  const std::string what = difference->name + " is " + difference->here + " here but " +
                           difference->there + " in the checkpoint (" + file.string() + ")";
  if (!force)
    throw InputError("--resume: " + what + "; use --resume --force to continue anyway");
  std::cout << "note: --resume --force: " << what << "; continuing with the values here"
            << std::endl;
}

OptionSpec resume_force_option() {
  return {"force", "",
          "with --resume: continue even if the case's parameters differ from the checkpoint's"};
}

} // namespace roche::app
