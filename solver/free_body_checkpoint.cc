// The committed state of FreeBodyProblem on disk, for --resume: the two last committed
// displacements and loads (the secant predictor of the next step) and the history of every
// quadrature point, one file per process (docs/run.md, "Checkpoints and --resume").
#include "solver/free_body_checkpoint.h"

#include "solver/free_body_problem.h"

#include "solver/free_body_problem_impl.h"

#include <deal.II/base/mpi.h>

#include "base/binary_archive.h"
#include "base/errors.h"
#include "base/printable.h"

#include <array>

namespace roche::solver {

namespace {

constexpr const char *kind = "fe-load-path";
constexpr std::uint32_t kind_version = 1;

std::filesystem::path rank_file(const std::filesystem::path &file, unsigned rank, unsigned size) {
  return size == 1 ? file : std::filesystem::path(file.string() + "." + std::to_string(rank));
}

constexpr unsigned tensor_index[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};

void put_tensors(std::vector<double> &out, std::size_t point,
                 const dealii::SymmetricTensor<2, 3> &t) {
  for (unsigned k = 0; k < 6; ++k)
    out[6 * point + k] = t[tensor_index[k][0]][tensor_index[k][1]];
}

void get_tensors(const std::vector<double> &in, std::size_t point,
                 dealii::SymmetricTensor<2, 3> &t) {
  for (unsigned k = 0; k < 6; ++k)
    t[tensor_index[k][0]][tensor_index[k][1]] = in[6 * point + k];
}

/// The file of this process, checked to belong to the set `expected` describes.
ArchiveReader open_checked(const std::filesystem::path &source, const CheckpointStamp &expected) {
  auto r = ArchiveReader::read(source, kind, kind_version);
  if (r.header().run_id != expected.run_id)
    throw InputError("--resume: " + source.string() +
                     " belongs to another run than the stepper checkpoint (run " +
                     printable(r.header().run_id) + ", not " + printable(expected.run_id) + ")");
  if (r.get<std::uint64_t>("sequence") != expected.sequence)
    throw InputError("--resume: " + source.string() + " was written at attempt " +
                     std::to_string(r.get<std::uint64_t>("sequence")) +
                     ", the stepper checkpoint at " + std::to_string(expected.sequence) +
                     " (a kill while writing?); start afresh without --resume");
  return r;
}

/// Throws on every process if `error` is set on any, with the message of the first process
/// that failed (rank 0 prints it).
void agree(const std::string &error, MPI_Comm comm) {
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(comm);
  const unsigned size = dealii::Utilities::MPI::n_mpi_processes(comm);
  const unsigned first = dealii::Utilities::MPI::min(error.empty() ? size : rank, comm);
  if (first == size)
    return;
  unsigned long n = error.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, static_cast<int>(first), comm);
  std::string message = error;
  message.resize(n);
  MPI_Bcast(message.data(), static_cast<int>(n), MPI_CHAR, static_cast<int>(first), comm);
  throw InputError(message);
}

const std::array<const char *, 4> vector_names = {"committed_solution", "previous_solution",
                                                  "committed_load", "previous_load"};

} // namespace

void check_free_body_checkpoint(const std::filesystem::path &file, const CheckpointStamp &expected,
                                MPI_Comm comm) {
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(comm);
  const unsigned size = dealii::Utilities::MPI::n_mpi_processes(comm);
  std::string error;
  try {
    const auto r = open_checked(rank_file(file, rank, size), expected);
    if (r.get<std::uint32_t>("n_processes") != size)
      throw InputError("--resume: " + rank_file(file, rank, size).string() + " was written by " +
                       std::to_string(r.get<std::uint32_t>("n_processes")) +
                       " process(es), this run has " + std::to_string(size));
  } catch (const InputError &e) {
    error = e.what();
  }
  agree(error, comm);
}

void FreeBodyProblem::save_checkpoint(const std::filesystem::path &file,
                                      const CheckpointStamp &stamp) const {
  const Impl &m = *impl_;
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(m.comm);
  const unsigned size = dealii::Utilities::MPI::n_mpi_processes(m.comm);
  ArchiveWriter w({kind, kind_version, stamp.run_id, stamp.input_key});
  w.put<std::uint64_t>("sequence", stamp.sequence);
  w.put<std::uint32_t>("n_processes", size);
  w.put<std::uint32_t>("rank", rank);
  w.put<std::uint64_t>("n_dofs", m.dof_handler->n_dofs());
  w.put<std::uint64_t>("n_owned_dofs", m.owned_dofs.n_elements());
  w.put<std::uint64_t>("n_points", m.points.size());
  w.put<std::uint32_t>("n_commits", m.n_commits);
  const std::array<const dealii::PETScWrappers::MPI::Vector *, 4> vectors = {
      &m.committed_solution, &m.previous_solution, &m.committed_load, &m.previous_load};
  for (unsigned v = 0; v < 4; ++v) {
    const PetscScalar *a;
    VecGetArrayRead(*vectors[v], &a);
    w.put_array<double>(vector_names[v], a, m.owned_dofs.n_elements());
    VecRestoreArrayRead(*vectors[v], &a);
  }
  const std::size_t n = m.points.size();
  std::vector<double> plastic(6 * n), strain(6 * n), stress(6 * n), accumulated(n), utilisation(n);
  std::vector<std::int32_t> region(n);
  for (std::size_t q = 0; q < n; ++q) {
    const auto &pt = m.points[q];
    put_tensors(plastic, q, pt.committed.history.plastic_strain);
    put_tensors(strain, q, pt.committed.strain);
    put_tensors(stress, q, pt.committed.stress);
    accumulated[q] = pt.committed.history.accumulated_plastic_strain;
    utilisation[q] = pt.committed.utilisation;
    region[q] = static_cast<std::int32_t>(pt.committed.region);
  }
  w.put_array("plastic_strain", plastic);
  w.put_array("accumulated_plastic_strain", accumulated);
  w.put_array("strain", strain);
  w.put_array("stress", stress);
  w.put_array("utilisation", utilisation);
  w.put_array("region", region);
  w.write(rank_file(file, rank, size));
  MPI_Barrier(m.comm);
  // A process resumed from this file starts with a new linear solver; this one does the same
  // from here on (no AMG hierarchy or interpolation kept across the checkpoint), so that the
  // solves after it, and hence steps.csv and summary.json, are the same bit for bit whether or
  // not the run was stopped here (docs/run.md#checkpoints). The preconditioner is only a cache
  // of the solver: the state saved above is not touched.
  m.linear_solver->reset();
}

void FreeBodyProblem::load_checkpoint(const std::filesystem::path &file,
                                      const CheckpointStamp &expected) {
  Impl &m = *impl_;
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(m.comm);
  const unsigned size = dealii::Utilities::MPI::n_mpi_processes(m.comm);
  const auto source = rank_file(file, rank, size);
  const std::size_t n_owned = m.owned_dofs.n_elements(), n = m.points.size();
  std::vector<std::vector<double>> vectors(4, std::vector<double>(n_owned));
  std::vector<double> plastic(6 * n), strain(6 * n), stress(6 * n), accumulated(n), utilisation(n);
  std::vector<std::int32_t> region(n);
  unsigned n_commits = 0;
  // Every process checks and reads its own file; all of them stop if one file is unusable.
  std::string error;
  try {
    const auto r = open_checked(source, expected);
    if (r.get<std::uint32_t>("n_processes") != size || r.get<std::uint32_t>("rank") != rank ||
        r.get<std::uint64_t>("n_dofs") != m.dof_handler->n_dofs() ||
        r.get<std::uint64_t>("n_owned_dofs") != n_owned || r.get<std::uint64_t>("n_points") != n)
      throw InputError("checkpoint " + source.string() +
                       " belongs to another mesh, element degree or process count");
    for (unsigned v = 0; v < 4; ++v)
      r.get_array(vector_names[v], vectors[v].data(), n_owned);
    r.get_array("plastic_strain", plastic.data(), plastic.size());
    r.get_array("accumulated_plastic_strain", accumulated.data(), n);
    r.get_array("strain", strain.data(), strain.size());
    r.get_array("stress", stress.data(), stress.size());
    r.get_array("utilisation", utilisation.data(), n);
    r.get_array("region", region.data(), n);
    n_commits = r.get<std::uint32_t>("n_commits");
  } catch (const InputError &e) {
    error = e.what();
  }
  agree(error, m.comm);

  for (std::size_t q = 0; q < n; ++q) {
    auto &pt = m.points[q];
    get_tensors(plastic, q, pt.committed.history.plastic_strain);
    get_tensors(strain, q, pt.committed.strain);
    get_tensors(stress, q, pt.committed.stress);
    pt.committed.history.accumulated_plastic_strain = accumulated[q];
    pt.committed.utilisation = utilisation[q];
    pt.committed.region = static_cast<materials::ReturnRegion>(region[q]);
  }
  const std::array<dealii::PETScWrappers::MPI::Vector *, 4> targets = {
      &m.committed_solution, &m.previous_solution, &m.committed_load, &m.previous_load};
  for (unsigned v = 0; v < 4; ++v) {
    PetscScalar *a;
    VecGetArray(*targets[v], &a);
    std::copy(vectors[v].begin(), vectors[v].end(), a);
    VecRestoreArray(*targets[v], &a);
  }
  m.n_commits = n_commits;
  rollback(); // trial := committed
}

} // namespace roche::solver
