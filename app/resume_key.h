#pragma once
// The input key of a case and the check that `--resume` makes with it: a checkpoint carries the
// key of the inputs it was made from, and a resume with other inputs stops with one line naming
// the first parameter that differs, unless --force (docs/run.md, "Checkpoints and --resume").
#include "app/command.h"

#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <string>
#include <vector>

namespace roche::app {

/// Every parameter value after parsing (the case file with its --set overrides), one
/// "Section/Name = value" line each in declaration order, numbers written canonically. Entries
/// matching `excluded` are left out: a name ("Mesh/Cache") or a whole section ("Output").
std::string case_input_key(const dealii::ParameterHandler &prm,
                           const std::vector<std::string> &excluded);

/// The input key of `roche dem`: the Body, Primary, Material and DEM sections but the limits
/// that may differ between segments of one run (Maximum orbits, Wall-clock limit, Checkpoint
/// interval, Threads) and the pile cache (Pile file), and the code version.
std::string dem_input_key(const dealii::ParameterHandler &prm);

/// The code version line of every key.
std::string code_version();

/// Stops (InputError: "--resume: <name> is <a> here but <b> in the checkpoint (<file>); use
/// --resume --force to continue anyway") if `here` and `in_checkpoint` differ; with `force`
/// prints that line as a note on stdout instead and returns.
void check_resume_key(const std::string &here, const std::string &in_checkpoint,
                      const std::filesystem::path &file, bool force);

/// The --force option of the commands that resume.
OptionSpec resume_force_option();

} // namespace roche::app
