#include "mesh/mesh_worker.h"

#include "base/binary_archive.h"
#include "base/errors.h"
#include "mesh/geometry_accuracy.h"
#include "mesh/gmsh_mesher.h"
#include "mesh/mass_properties.h"
#include "mesh/mesh_cache.h"
#include "mesh/mesh_quality.h"

#include <atomic>
#include <cerrno>
#include <fcntl.h>
#include <fstream>
#include <pthread.h>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

namespace roche::mesh {

namespace {

constexpr const char *kind = "mesh-request";
constexpr std::uint32_t kind_version = 1;

std::filesystem::path &worker_executable() {
  static std::filesystem::path executable;
  return executable;
}

void write_request(const BodyShape &shape, const MeshParameters &p,
                   const std::filesystem::path &file) {
  ArchiveWriter w({kind, kind_version, "", ""});
  std::vector<double> vertices;
  vertices.reserve(3 * shape.surface.vertices.size());
  for (const auto &v : shape.surface.vertices)
    vertices.insert(vertices.end(), {v[0], v[1], v[2]});
  std::vector<std::uint32_t> triangles;
  triangles.reserve(3 * shape.surface.triangles.size());
  for (const auto &t : shape.surface.triangles)
    triangles.insert(triangles.end(), {t[0], t[1], t[2]});
  w.put_array("vertices", vertices);
  w.put_array("triangles", triangles);
  w.put("analytic", shape.ellipsoid_semiaxes.has_value());
  const auto axes = shape.ellipsoid_semiaxes.value_or(std::array<double, 3>{0, 0, 0});
  w.put_array("semiaxes", axes.data(), 3);
  const MassProperties &m = shape.mass_properties;
  w.put("volume", m.volume);
  w.put_array("centre_of_mass", m.centre_of_mass.data(), 3);
  w.put_array("inertia", m.inertia.data(), 9);
  w.put_array("principal_moments", m.principal_moments.data(), 3);
  w.put_array("principal_axes", m.principal_axes.data(), 9);
  w.put_array("deeve", m.deeve.data(), 3);
  w.put("element_size", p.element_size);
  w.put<std::uint32_t>("elements_across", p.elements_across);
  w.put("surface_grading", p.surface_grading);
  w.put("grading_depth", p.grading_depth);
  w.put<std::uint32_t>("geometry", static_cast<std::uint32_t>(p.geometry));
  w.put<std::uint32_t>("mass_correction", static_cast<std::uint32_t>(p.mass_correction));
  w.put("verbose", p.verbose);
  w.write(file);
}

void read_request(const std::filesystem::path &file, BodyShape &shape, MeshParameters &p) {
  const auto r = ArchiveReader::read(file, kind, kind_version);
  const auto vertices = r.get_array<double>("vertices");
  const auto triangles = r.get_array<std::uint32_t>("triangles");
  shape.surface.source = "the body's surface";
  for (std::size_t i = 0; i + 2 < vertices.size(); i += 3)
    shape.surface.vertices.push_back(Vec3(vertices[i], vertices[i + 1], vertices[i + 2]));
  for (std::size_t i = 0; i + 2 < triangles.size(); i += 3)
    shape.surface.triangles.push_back({triangles[i], triangles[i + 1], triangles[i + 2]});
  if (r.get_flag("analytic")) {
    std::array<double, 3> axes{};
    r.get_array("semiaxes", axes.data(), 3);
    shape.ellipsoid_semiaxes = axes;
  }
  MassProperties &m = shape.mass_properties;
  m.volume = r.get<double>("volume");
  r.get_array("centre_of_mass", m.centre_of_mass.data(), 3);
  r.get_array("inertia", m.inertia.data(), 9);
  r.get_array("principal_moments", m.principal_moments.data(), 3);
  r.get_array("principal_axes", m.principal_axes.data(), 9);
  r.get_array("deeve", m.deeve.data(), 3);
  p.element_size = r.get<double>("element_size");
  p.elements_across = r.get<std::uint32_t>("elements_across");
  p.surface_grading = r.get<double>("surface_grading");
  p.grading_depth = r.get<double>("grading_depth");
  p.geometry = static_cast<MeshParameters::Geometry>(r.get<std::uint32_t>("geometry"));
  p.mass_correction =
      static_cast<MeshParameters::MassCorrection>(r.get<std::uint32_t>("mass_correction"));
  p.verbose = r.get_flag("verbose");
  p.cache = false;
}

std::string read_text(const std::filesystem::path &file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

void use_mesh_worker(const std::filesystem::path &executable) {
  worker_executable() = executable;
}

TetMesh generate_tet_mesh_isolated(const BodyShape &shape, const MeshParameters &parameters) {
  const std::filesystem::path executable = worker_executable();
  if (executable.empty())
    return generate_tet_mesh(shape, parameters);
  check_mesh_size(shape, parameters); // bad sizes fail here, with the usual message
  static std::atomic<unsigned> counter{0};
  const auto folder =
      std::filesystem::temp_directory_path() /
      ("roche-mesh-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  struct Cleanup {
    std::filesystem::path folder;
    ~Cleanup() {
      std::error_code ignored;
      std::filesystem::remove_all(folder, ignored);
    }
  } cleanup{folder};
  write_request(shape, parameters, folder / "request.bin");

  // The same arguments, folder and environment for every child: nothing of the parent's
  // situation reaches its heap.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  if (!parameters.verbose) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  std::string exe = executable.string(), command = mesh_worker_command;
  char *argv[] = {exe.data(), command.data(), nullptr};
  char path_variable[] = "PATH=/usr/bin:/bin";
  char *env[] = {path_variable, nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv, env);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    return generate_tet_mesh(shape, parameters); // no child possible: mesh here
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0) {
    std::string message = read_text(folder / "error.txt");
    if (message.empty())
      message = "the meshing process ended with status " + std::to_string(status);
    for (std::string::size_type at; (at = message.find("the body's surface")) != std::string::npos;)
      message.replace(at, 18, shape.surface.source);
    if (code == 2)
      throw InputError(message);
    throw ComputationError(message);
  }
  TetMesh mesh = load_tet_mesh(folder / "result.bin");
  // The report as a mesh read from the cache gets it: against this shape, with the correction.
  compute_mesh_report(mesh, shape);
  apply_mass_correction(mesh, parameters.mass_correction);
  return mesh;
}

namespace {
/// The worker's job: read request.bin, mesh, write result.bin (or error.txt); the exit code.
int mesh_request_in_current_folder() {
  try {
    BodyShape shape;
    MeshParameters parameters;
    read_request("request.bin", shape, parameters);
    const TetMesh mesh = generate_tet_mesh(shape, parameters);
    save_tet_mesh(mesh, "result.bin");
    return 0;
  } catch (const InputError &error) {
    std::ofstream("error.txt") << error.what();
    return 2;
  } catch (const std::exception &error) {
    std::ofstream("error.txt") << error.what();
    return 3;
  }
}
} // namespace

int mesh_worker_main() {
  // On a thread of its own: glibc gives a thread's first allocation a fresh arena, so gmsh's
  // heap starts empty whatever the start-up of the process left on the main heap. That start-up
  // is not the same every time: libfltk (loaded with gmsh) reads and rewrites
  // /etc/fltk/fltk.org/fltk.prefs in its static initialisers when it may write there (as root),
  // and a process that starts while another rewrites the file reads part of it, keeps fewer
  // allocations, and gmsh's address-ordered sets then met another heap
  // (docs/mesh.md#reproducibility). The stack is as large as a main thread's usually is.
  int code = 3;
  pthread_attr_t attributes;
  pthread_attr_init(&attributes);
  pthread_attr_setstacksize(&attributes, std::size_t(64) << 20);
  pthread_t thread;
  auto body = [](void *result) -> void * {
    *static_cast<int *>(result) = mesh_request_in_current_folder();
    return nullptr;
  };
  const int created = pthread_create(&thread, &attributes, body, &code);
  pthread_attr_destroy(&attributes);
  if (created != 0)
    return mesh_request_in_current_folder();
  pthread_join(thread, nullptr);
  return code;
}

} // namespace roche::mesh
