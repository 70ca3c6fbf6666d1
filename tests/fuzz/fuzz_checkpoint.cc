// Fuzz target: the files of Roche's binary format (base/binary_archive.*) that --resume and the
// mesh cache read back: the FE stepper checkpoint (solver/stepper_checkpoint.cc, from memory and
// from a file), the FE load-path files' checks (solver/free_body_checkpoint.cc), the DEM
// checkpoint (dem/checkpoint.cc) and a cached mesh (mesh/mesh_cache.cc, whose contract is a
// ComputationError: an unreadable cache entry is rebuilt). Every input is tried as it is and
// once more with its length field and CRC-32 repaired, so that mutations get past the checksum
// into the sections.
#include "tests/fuzz/fuzz_target.h"

#include "base/binary_archive.h"
#include "dem/checkpoint.h"
#include "mesh/mesh_cache.h"
#include "solver/stepper_checkpoint.h"
#ifndef ROCHE_FUZZ_WITHOUT_SOLVER
#include "solver/free_body_checkpoint.h"

#include <mpi.h>
#endif

#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

namespace {

using namespace roche;

constexpr std::size_t prefix_size = 8 + 4 + 8; // magic, format version, payload length

/// The input with a consistent length field and checksum (if it starts like an archive).
std::string repaired(std::string bytes) {
  if (bytes.size() < prefix_size + 4 || bytes.compare(0, 8, "ROCHEBIN") != 0)
    return bytes;
  const std::uint64_t length = bytes.size() - prefix_size - 4;
  std::memcpy(bytes.data() + 12, &length, 8);
  const auto crc = static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef *>(bytes.data() + prefix_size),
            static_cast<uInt>(length)));
  std::memcpy(bytes.data() + prefix_size + length, &crc, 4);
  return bytes;
}

#ifndef ROCHE_FUZZ_WITHOUT_SOLVER
void ensure_mpi() {
  static const bool initialised = [] {
    int done = 0;
    MPI_Initialized(&done);
    if (!done) {
      MPI_Init(nullptr, nullptr);
      std::atexit([] { MPI_Finalize(); });
    }
    return true;
  }();
  (void)initialised;
}
#endif

std::string file_bytes(const std::filesystem::path &file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void check_all(const std::string &bytes) {
  // Stepper state from memory (as the orbit cycle's saved states) and from a file (--resume).
  fuzz::accepts("StepperState::deserialise", [&] { solver::StepperState::deserialise(bytes); });
  const auto file = fuzz::scratch_file("checkpoint.bin", bytes.data(), bytes.size());
  fuzz::accepts("read_stepper_checkpoint", [&] { solver::read_stepper_checkpoint(file); });

  // The load-path file of one process, checked against the stamp its own header names.
  solver::CheckpointStamp stamp;
  bool has_header = false;
  fuzz::accepts("ArchiveReader (fe-load-path)", [&] {
    const ArchiveReader r(bytes, "checkpoint.bin", "fe-load-path", 1);
    stamp.run_id = r.header().run_id;
    stamp.input_key = r.header().input_key;
    has_header = true;
    if (r.has("sequence"))
      stamp.sequence = r.get<std::uint64_t>("sequence");
  });
#ifndef ROCHE_FUZZ_WITHOUT_SOLVER
  if (has_header)
    fuzz::accepts("check_free_body_checkpoint",
                  [&] { solver::check_free_body_checkpoint(file, stamp, MPI_COMM_SELF); });
#else
  (void)has_header;
#endif

  // DEM checkpoint.
  fuzz::accepts("dem::read_checkpoint", [&] { dem::read_checkpoint(file); });

  // Mesh cache entry: whatever reads must be a mesh whose indices are in range.
  mesh::TetMesh m;
  std::istringstream in(bytes);
  if (fuzz::accepts(
          "read_tet_mesh", [&] { m = mesh::read_tet_mesh(in, "mesh.bin"); },
          /*computation_error_ok=*/true)) {
    const std::size_t nv = m.vertices.size();
    for (const auto &c : m.cells)
      for (unsigned k : c)
        if (k >= nv)
          fuzz::fail("read_tet_mesh returned a cell naming vertex " + std::to_string(k) + " of " +
                     std::to_string(nv));
    for (const auto &f : m.boundary_faces)
      for (unsigned k : f)
        if (k >= nv)
          fuzz::fail("read_tet_mesh returned a boundary face naming vertex " + std::to_string(k) +
                     " of " + std::to_string(nv));
    for (const auto &v : m.vertices)
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        fuzz::fail("read_tet_mesh returned a non-finite vertex");
  }
}

} // namespace

std::vector<std::string> roche::fuzz::builtin_seeds() {
  std::vector<std::string> seeds;
  // Stepper states: a fresh one and one in the middle of an onset bracket, in a stamped file.
  solver::StepperState s;
  seeds.push_back(s.serialise());
  s.ramp_done = true;
  s.next_index = 17;
  s.distance = 2.3;
  s.step = 0.05;
  s.onset_distance = 2.35;
  s.onset_upper_bound = 2.4;
  s.collapse_criterion = "compliance";
  const auto stepper = scratch_directory() / "seed-stepper.bin";
  solver::write_stepper_checkpoint(stepper, s, {"00112233445566aa", "Material/Cohesion = 4\n", 17});
  seeds.push_back(file_bytes(stepper));

  // A load-path file of one process (the sections the checks read, and a vector).
  ArchiveWriter w({"fe-load-path", 1, "00112233445566aa", "Material/Cohesion = 4\n"});
  w.put<std::uint64_t>("sequence", 17);
  w.put<std::uint32_t>("n_processes", 1);
  w.put<std::uint32_t>("rank", 0);
  w.put<std::uint64_t>("n_dofs", 3);
  w.put_array<double>("committed_solution", std::vector<double>{1, 2, 3});
  seeds.push_back(w.bytes());

  // A DEM checkpoint of three particles.
  dem::Checkpoint c;
  c.run_id = "00112233445566aa";
  c.input_key = "DEM/Particle count = 3\n";
  c.key = "shape=ellipsoid count=3";
  auto &p = c.system.particles;
  for (int i = 0; i < 3; ++i)
    p.add(dem::Vec3(700.0 * i, 0, 0), dem::Vec3(0, 0, 0), 300, 1e11);
  c.system.gravity = c.system.acc = c.system.alpha =
      std::vector<dem::Vec3>(3, dem::Vec3(0, 0, -1e-3));
  c.system.time_step = 0.3;
  c.system.skin = 30;
  c.system.contacts.pairs.push_back({0, 1});
  c.system.contacts.states.emplace_back();
  c.system.contacts.overlaps.push_back(1e-3);
  c.segments.push_back({12.5, 0});
  const auto dem_file = scratch_directory() / "seed-dem.bin";
  dem::write_checkpoint(dem_file, c);
  seeds.push_back(file_bytes(dem_file));

  // A cached mesh of one tetrahedron.
  mesh::TetMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.cells = {{0, 1, 2, 3}};
  m.boundary_faces = mesh::boundary_faces_of(m.cells, m.vertices);
  std::ostringstream out;
  mesh::write_tet_mesh(out, m);
  seeds.push_back(out.str());

  // Regressions. A cached mesh whose boundary face names a vertex it does not have (was read
  // past the end of the vertices).
  m.boundary_faces[0][2] = 2051;
  std::ostringstream bad_mesh;
  mesh::write_tet_mesh(bad_mesh, m);
  seeds.push_back(bad_mesh.str());
  // A section name with a newline, twice (the name went into the message as it was).
  ArchiveWriter twice({"dem-checkpoint", 1, "00112233445566aa", ""});
  twice.put<double>("pile/n\nf -1 -2 -3", 1);
  twice.put<double>("pile/n\nf -1 -2 -3", 2);
  seeds.push_back(twice.bytes());
  return seeds;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
#ifndef ROCHE_FUZZ_WITHOUT_SOLVER
  ensure_mpi();
#endif
  const std::string bytes = roche::fuzz::as_string(data, size);
  check_all(bytes);
  const std::string fixed = repaired(bytes);
  if (fixed != bytes)
    check_all(fixed);
  return 0;
}
