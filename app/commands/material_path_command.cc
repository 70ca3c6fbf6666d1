// roche material-path <path.prm>: drives one material point of the `Material` section along a
// prescribed strain or mixed stress/strain path (no mesh) and writes the response as a table and
// a picture in the (I1, sqrt J2) plane with the yield cone. For calibrating and seeing the law.
#include "app/command.h"
#include "app/json.h"
#include "app/plotting.h"
#include "base/errors.h"
#include "materials/elastic_moduli.h"
#include "materials/make_stress_update.h"
#include "materials/material_parameters.h"
#include "materials/material_point_driver.h"
#include "materials/stress_invariants.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace roche::app {

namespace {

using namespace roche::materials;

struct PathParameters {
  std::string kind = "triaxial compression";
  double confining_stress = 1e4; ///< [Pa], compressive magnitude
  unsigned int steps = 100;
  double maximum_strain = 0.01; ///< [-]
  unsigned int cycles = 3;

  static void declare_parameters(dealii::ParameterHandler &prm) {
    prm.enter_subsection("Path");
    prm.declare_entry(
        "Kind", "triaxial compression",
        dealii::Patterns::Selection("triaxial compression|triaxial extension|simple shear|"
                                    "hydrostatic tension|cyclic shear"),
        "Loading path from the isotropic state at the confining stress. triaxial compression / "
        "extension: lateral stresses held at the confining stress, axial (z) strain driven "
        "down / up by the maximum strain. simple shear: shear strain gamma_xy driven to the "
        "maximum strain, normal stress sigma_yy held at the confining stress, eps_xx and eps_zz "
        "held. hydrostatic tension: volumetric strain increased by the maximum strain (to the "
        "apex). cyclic shear: simple shear with gamma_xy a triangle wave of amplitude the "
        "maximum strain.");
    prm.declare_entry("Confining stress (kPa)", "10", dealii::Patterns::Double(0),
                      "Initial isotropic compression, held on the stress-controlled components "
                      "[kPa], >= 0 (compression positive here; stresses are tension positive).");
    prm.declare_entry("Number of steps", "100", dealii::Patterns::Integer(1),
                      "Load steps along the path (one CSV row each).");
    prm.declare_entry("Maximum strain (%)", "1", dealii::Patterns::Double(),
                      "Magnitude of the driven strain at the end of the path (amplitude for "
                      "cyclic shear) [%]: axial strain, engineering shear strain gamma_xy, or "
                      "volumetric strain.");
    prm.declare_entry("Number of cycles", "3", dealii::Patterns::Integer(1),
                      "Cycles of the triangle wave (cyclic shear only).");
    prm.leave_subsection();
  }

  void parse_parameters(dealii::ParameterHandler &prm) {
    prm.enter_subsection("Path");
    kind = prm.get("Kind");
    confining_stress = prm.get_double("Confining stress (kPa)") * 1e3;
    steps = static_cast<unsigned int>(prm.get_integer("Number of steps"));
    maximum_strain = prm.get_double("Maximum strain (%)") / 100;
    cycles = static_cast<unsigned int>(prm.get_integer("Number of cycles"));
    prm.leave_subsection();
    if (!(maximum_strain > 0) || !(maximum_strain < 1))
      throw InputError("Path/Maximum strain (%) must lie in (0, 100)");
    if (kind == "cyclic shear" && steps < 4 * cycles)
      throw InputError("Path/Number of steps must be at least 4 x Number of cycles for cyclic "
                       "shear (" +
                       std::to_string(4 * cycles) + ")");
  }
};

// Triangle wave of period 1: 0 -> 1 -> -1 -> 0.
double triangle(double t) {
  const double phase = t - std::floor(t);
  return phase < 0.25 ? 4 * phase : phase < 0.75 ? 2 - 4 * phase : 4 * phase - 4;
}

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v + 0.0; // + 0.0: no "-0" in the table
  return s.str();
}

/// material-path.png: the path with the cone (and residual cone, cut-off).
void draw_path(const MaterialParameters &material, const PathParameters &path,
               const std::filesystem::path &csv_file, const std::filesystem::path &png_file) {
  const ConeConstants cone = material.cone();
  const double p0 = path.confining_stress;
  std::vector<std::string> args = {csv_file.string(),
                                   png_file.string(),
                                   "--k-kpa",
                                   number(cone.k / 1e3),
                                   "--s",
                                   number(cone.s),
                                   "--kind",
                                   path.kind,
                                   "--title",
                                   path.kind + ", confining " + number(p0 / 1e3) + " kPa",
                                   "--material",
                                   material.describe()};
  if (material.softening && material.matching != ConeMatching::native) {
    args.push_back("--residual-k-kpa");
    args.push_back(number(material.k_per_cohesion() * material.residual_cohesion / 1e3));
  }
  if (material.tension_cutoff) {
    args.push_back("--cutoff-mean-kpa");
    args.push_back(number(material.tension_cutoff_mean_stress / 1e3));
  }
  run_plot_script("material_path.py", args);
  std::cout << "wrote " << png_file.string() << "\n";
}

/// The controls of step at path parameter t in (0, 1] from the confined state e0 (confining
/// stress p0); `control` is the controlled strain (or shear) of the step.
MixedControl path_control(const PathParameters &path, const Strain &e0, double p0, double t,
                          double &control) {
  MixedControl c = MixedControl::all_strain(e0);
  if (path.kind == "triaxial compression" || path.kind == "triaxial extension") {
    control = (path.kind == "triaxial compression" ? -1 : 1) * path.maximum_strain * t;
    c.control[0] = c.control[1] = Control::stress;
    c.value[0] = c.value[1] = -p0;
    c.value[2] = e0[2][2] + control;
  } else if (path.kind == "hydrostatic tension") {
    control = path.maximum_strain * t;
    for (unsigned int d = 0; d < 3; ++d)
      c.value[d] = e0[d][d] + control / 3;
  } else { // simple shear, cyclic shear
    control = path.maximum_strain * (path.kind == "simple shear" ? t : triangle(t * path.cycles));
    c.control[1] = Control::stress;
    c.value[1] = -p0;
    c.value[3] = control / 2; // tensor component eps_xy = gamma_xy / 2
  }
  return c;
}

} // namespace

class MaterialPathCommand : public Command {
public:
  std::string name() const override { return "material-path"; }
  std::string summary() const override {
    return "drive one material point along a strain / stress path (no mesh)";
  }
  std::string description() const override {
    return "Reads a Material section and a Path section, drives a single material point from the "
           "isotropic state at the confining stress along the path (triaxial compression or "
           "extension at constant confining stress, simple shear, hydrostatic tension to the "
           "apex, cyclic shear; stress-controlled components are solved by a local Newton "
           "iteration with the consistent tangent) and writes material-path.csv (per step: strain, "
           "stress, I1, sqrt J2, trial yield value, region, state = accumulated and tensor "
           "plastic strain, utilisation) and "
           "material-path.png (the path in the (I1, sqrt J2) plane with the cone). For triaxial "
           "paths it prints the limit deviator against the Drucker-Prager closed form.";
  }
  void declare_parameters(dealii::ParameterHandler &prm) const override {
    MaterialParameters::declare_parameters(prm);
    PathParameters::declare_parameters(prm);
  }

  int run(const CommandContext &context) const override {
    MaterialParameters material;
    material.parse_parameters(*context.parameters);
    PathParameters path;
    path.parse_parameters(*context.parameters);
    const auto law = make_stress_update(material);
    const ConeConstants cone = material.cone();
    std::cout << "material: " << law->describe() << "\n"
              << "path: " << path.kind << ", confining stress " << path.confining_stress / 1e3
              << " kPa, " << path.steps << " steps, maximum strain " << path.maximum_strain * 100
              << " %\n";

    const double p0 = path.confining_stress;
    const ElasticModuli el =
        ElasticModuli::from_youngs_poisson(material.youngs_modulus, material.poisson_ratio);
    const Strain e0 = el.strain(-p0 * dealii::unit_symmetric_tensor<3>());
    MaterialPointDriver driver(*law);
    driver.step(MixedControl::all_strain(e0));

    std::ostringstream csv;
    csv << "step,control_strain_percent,eps_xx,eps_yy,eps_zz,eps_xy,eps_xz,eps_yz,"
           "sigma_xx_kPa,sigma_yy_kPa,sigma_zz_kPa,sigma_xy_kPa,sigma_xz_kPa,sigma_yz_kPa,"
           "I1_kPa,sqrt_J2_kPa,yield_value_kPa,region,accumulated_plastic_strain,"
           "volumetric_plastic_strain,eps_p_xx,eps_p_yy,eps_p_zz,eps_p_xy,eps_p_xz,eps_p_yz,"
           "utilisation,newton_iterations\n";
    auto row = [&](unsigned int step, double control) {
      const StressUpdateResult &r = driver.result();
      csv << step << "," << number(control * 100);
      for (unsigned int i = 0; i < 6; ++i)
        csv << "," << number(driver.strain().access_raw_entry(i));
      for (unsigned int i = 0; i < 6; ++i)
        csv << "," << number(r.stress.access_raw_entry(i) / 1e3);
      csv << "," << number(first_invariant(r.stress) / 1e3) << ","
          << number(sqrt_j2(r.stress) / 1e3) << "," << number(r.yield_value / 1e3) << ","
          << to_string(r.region) << "," << number(r.state.accumulated_plastic_strain) << ","
          << number(trace(r.state.plastic_strain));
      for (unsigned int i = 0; i < 6; ++i)
        csv << "," << number(r.state.plastic_strain.access_raw_entry(i));
      csv << "," << number(r.utilisation) << "," << driver.last_iterations() << "\n";
    };
    row(0, 0);

    int first_yield = -1;
    double peak_q = sqrt_j2(driver.result().stress);
    for (unsigned int i = 1; i <= path.steps; ++i) {
      double control = 0;
      const MixedControl c =
          path_control(path, e0, p0, static_cast<double>(i) / path.steps, control);
      try {
        driver.step(c);
      } catch (const ComputationError &e) {
        throw ComputationError("material-path: step " + std::to_string(i) + " of " +
                               std::to_string(path.steps) + ": " + e.what());
      }
      row(i, control);
      if (first_yield < 0 && driver.result().region != ReturnRegion::elastic)
        first_yield = static_cast<int>(i);
      peak_q = std::max(peak_q, sqrt_j2(driver.result().stress));
    }

    const auto csv_file = context.output_directory / "material-path.csv";
    write_file_atomically(csv_file, csv.str());
    std::cout << "wrote " << csv_file.string() << "\n";

    const StressUpdateResult &last = driver.result();
    if (first_yield > 0)
      std::cout << "first return at step " << first_yield << "; ";
    else
      std::cout << "elastic throughout; ";
    std::cout << "final state: " << to_string(last.region) << ", I1 "
              << first_invariant(last.stress) / 1e3 << " kPa, sqrt(J2) "
              << sqrt_j2(last.stress) / 1e3 << " kPa, peak sqrt(J2) " << peak_q / 1e3
              << " kPa, accumulated plastic strain " << last.state.accumulated_plastic_strain
              << "\n";
    if (material.model == "drucker-prager" && !material.softening &&
        (path.kind == "triaxial compression" || path.kind == "triaxial extension")) {
      // Closed form (docs/materials.md): D = (k + 3 s p0) / (1/sqrt3 -+ s).
      const double sign = path.kind == "triaxial compression" ? -1 : 1;
      const double limit = (cone.k + 3 * cone.s * p0) / (1 / std::sqrt(3.0) + sign * cone.s);
      std::cout << "limit deviator |sigma_zz - sigma_xx|: "
                << std::abs(last.stress[2][2] - last.stress[0][0]) / 1e3
                << " kPa; Drucker-Prager closed form " << limit / 1e3 << " kPa\n";
    }

    draw_path(material, path, csv_file, context.output_directory / "material-path.png");
    return 0;
  }
};

ROCHE_REGISTER_COMMAND(MaterialPathCommand, "material-path");

} // namespace roche::app
