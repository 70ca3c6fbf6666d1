// Fuzz target: case parameter files and --set overrides, as `roche run` reads a case:
// read_case_parameters (app/parameter_file.cc on a ParameterHandler with every case section),
// then parse_case_setup (every section's own checks, the shape loaded), the plausibility checks
// (app/case_checks.cc) and, for a value rejected after parsing, locate_parameter_error (which
// names the file and line or the --set). An input is the .prm text, optionally followed by a
// line "#%set" and one override "Section/Parameter=value" per line ('#' starts a comment in a
// .prm, so the marker line is harmless to the parser). A shape file larger than 64 KiB
// (Phobos) is replaced by a small cube, so that an input costs milliseconds; the shape
// readers have their own targets.
#include "tests/fuzz/fuzz_target.h"

#include "app/case_checks.h"
#include "app/case_parameters.h"
#include "app/case_setup.h"
#include "app/parameter_file.h"
#include "base/errors.h"

#include <deal.II/base/parameter_handler.h>

#include <fstream>
#include <system_error>

namespace {

const char *const cube_obj = "v -5 -5 -5\nv 5 -5 -5\nv 5 5 -5\nv -5 5 -5\nv -5 -5 5\nv 5 -5 5\n"
                             "v 5 5 5\nv -5 5 5\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\n"
                             "f 3 4 8 7\nf 4 1 5 8\n";
constexpr std::uintmax_t largest_shape_file = 64 * 1024;

std::string body_shape_file(dealii::ParameterHandler &prm) {
  prm.enter_subsection("Body");
  const std::string shape = prm.get("Shape"), file = prm.get("Shape file");
  prm.leave_subsection();
  return shape == "file" ? file : "";
}

} // namespace

std::vector<std::string> roche::fuzz::builtin_seeds() {
  // The corpus holds the example cases; these add overrides.
  return {"subsection Body\n  set Shape = ellipsoid\nend\n#%set\nMesh/Element size (km)=4\n"
          "Orbit/Start distance=3\n",
          "#%set\nBody/Shape=sphere\nBody/Radius (km)=11\nMaterial/Cohesion (kPa)=-1\n",
          "subsection Material\n  set Friction angle (deg) = 30\nend\n#%set\nNo/Such=1\n"};
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  using namespace roche;
  const std::string input = fuzz::as_string(data, size);
  std::string text = input;
  std::vector<std::string> overrides;
  const std::string marker = "#%set\n";
  const std::size_t at = input.rfind(marker, 0) == 0 ? 0 : input.find("\n" + marker);
  if (at != std::string::npos) {
    const std::size_t begin = at == 0 ? marker.size() : at + 1 + marker.size();
    text = input.substr(0, at == 0 ? 0 : at + 1);
    std::size_t p = begin;
    while (p < input.size()) {
      const std::size_t e = std::min(input.find('\n', p), input.size());
      if (e > p)
        overrides.push_back(input.substr(p, e - p));
      p = e + 1;
    }
  }
  static const std::filesystem::path cube =
      fuzz::scratch_file("cube.obj", cube_obj, std::char_traits<char>::length(cube_obj));
  const auto file = fuzz::scratch_file("case.prm", text.data(), text.size());
  const auto directory = file.parent_path();

  dealii::ParameterHandler prm;
  if (!fuzz::accepts("read_case_parameters",
                     [&] { app::read_case_parameters(prm, file, overrides); }))
    return 0;
  if (const std::string shape = body_shape_file(prm); !shape.empty()) {
    std::filesystem::path path = shape;
    if (path.is_relative())
      path = directory / path;
    std::error_code error;
    if (std::filesystem::is_regular_file(path, error) &&
        std::filesystem::file_size(path, error) > largest_shape_file)
      app::apply_override(prm, "Body/Shape file=" + cube.string());
  }
  fuzz::accepts("parse_case_setup", [&] {
    try {
      const app::CaseSetup setup = app::parse_case_setup(prm, directory);
      app::check_case_plausibility(setup, /*force=*/false);
    } catch (const InputError &error) {
      throw InputError(app::locate_parameter_error(prm, file, overrides, error.what()));
    }
  });
  return 0;
}
