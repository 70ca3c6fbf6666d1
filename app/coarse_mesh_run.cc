#include "app/coarse_mesh_run.h"

#include "app/subprocess_runner.h"
#include "base/errors.h"

#include <cctype>
#include <chrono>
#include <thread>

namespace roche::app {

namespace {
/// A parameter value as every summary writes numbers (10 significant digits).
std::string number(double x) {
  std::string text = to_text(Json(x)); // ends in a newline
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.pop_back();
  return text;
}
} // namespace

std::optional<Json> run_coarse_mesh(const CommandContext &context,
                                    const FiniteElementSettings &settings, double element_size,
                                    double ratio, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::optional<Json> summary;
  std::string failure;
  if (rank == 0) {
    const auto folder = context.output_directory / "error-estimate";
    std::filesystem::create_directories(folder);
    ChildRun child;
    for (const auto &o : context.overrides)
      child.arguments.insert(child.arguments.end(), {"--set", o});
    // After the user's settings, so these win: the coarse mesh and the resolved settings.
    for (const std::string &o : std::vector<std::string>{
             "Mesh/Element size (km)=" + number(ratio * element_size / 1e3),
             "Mesh/Elements across=0", "Accuracy/Distance tolerance (%)=0",
             "Accuracy/Error estimate=none", "Output/Plots=false",
             "Solver/Element degree=" + std::to_string(settings.solver.element_degree),
             "Orbit/Collapse tolerance (primary radii)=" + number(settings.orbit.minimum_step),
             "Orbit/Compliance divergence factor=" + number(settings.orbit.compliance_divergence)})
      child.arguments.insert(child.arguments.end(), {"--set", o});
    // --overwrite: the coarse run of a resumed run is made again, not moved aside beside itself.
    child.arguments.insert(child.arguments.begin(),
                           {"run", "--overwrite", "--output", folder.string()});
    child.arguments.push_back(std::filesystem::absolute(context.parameter_file).string());
    child.log = folder / "log.txt";
    std::vector<ChildRun> children{child};
    run_children(children, 1);
    if (children[0].exit_code != 0)
      failure = "the coarse run of the two-mesh error estimate (" + children[0].log.string() +
                ") failed: " + last_line(children[0].log);
    else
      summary = read_json_file(folder / "summary.json");
  }
  // The other ranks wait in a non-blocking barrier and sleep: a blocking MPI wait would
  // busy-poll a core the child needs.
  MPI_Request request;
  MPI_Ibarrier(comm, &request);
  for (int done = 0; !done;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (!done)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  int failed = failure.empty() ? 0 : 1;
  MPI_Bcast(&failed, 1, MPI_INT, 0, comm);
  if (failed)
    throw ComputationError(rank == 0 ? failure : "the coarse run of the error estimate failed");
  return summary;
}

} // namespace roche::app
