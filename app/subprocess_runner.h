#pragma once
// Running roche itself on many variants of a case (sweeps, critical cohesion): each variant is
// a child process `roche <command> --set ... --output DIR case.prm` with a clean environment (an
// MPI-initialised parent must not leak its MPI variables into the children).
#include <filesystem>
#include <string>
#include <vector>

namespace roche::app {

struct ChildRun {
  std::vector<std::string> arguments; ///< after the executable name
  std::filesystem::path log;          ///< stdout and stderr go here
  int exit_code = -1;                 ///< filled by run_children
};

/// Run the children, at most `jobs` at a time; returns when all have finished.
void run_children(std::vector<ChildRun> &children, unsigned jobs);

/// The last non-empty line of a log file (the one-line error of a failed child).
std::string last_line(const std::filesystem::path &file);

} // namespace roche::app
