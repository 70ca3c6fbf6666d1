#include "materials/material_parameters.h"

#include "base/errors.h"
#include "materials/elastic_moduli.h"

#include <cmath>
#include <sstream>

namespace roche::materials {

namespace {
constexpr double deg = M_PI / 180.0;
} // namespace

ConeConstants MaterialParameters::cone() const {
  if (matching == ConeMatching::native)
    return {native_k, native_s};
  return match_cone(matching, cohesion, friction_angle);
}

double MaterialParameters::k_per_cohesion() const {
  if (matching == ConeMatching::native)
    return 0;
  return match_cone(matching, 1.0, friction_angle).k;
}

std::string MaterialParameters::describe() const {
  std::ostringstream s;
  const auto c = cone();
  s << model << ": E = " << youngs_modulus / 1e6 << " MPa, nu = " << poisson_ratio;
  if (bulk_shear_input) {
    const ElasticModuli el = ElasticModuli::from_youngs_poisson(youngs_modulus, poisson_ratio);
    s << " (from K = " << el.bulk / 1e6 << " MPa, G = " << el.shear / 1e6 << " MPa)";
  }
  if (model != "elastic") {
    s << ", C = " << cohesion / 1e3 << " kPa, phi = " << friction_angle / deg
      << " deg, psi = " << dilatancy_angle / deg << " deg ("
      << (associated ? "associated" : "non-associated") << "), DP matching " << to_string(matching)
      << " (k = " << c.k / 1e3 << " kPa, s = " << c.s << ")";
    if (tension_cutoff)
      s << ", tension cut-off at mean stress " << tension_cutoff_mean_stress / 1e3 << " kPa";
    if (softening)
      s << ", cohesion softening to " << residual_cohesion / 1e3 << " kPa at plastic strain "
        << softening_plastic_strain;
  }
  return s.str();
}

void MaterialParameters::declare_parameters(dealii::ParameterHandler &prm) {
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Selection;
  prm.enter_subsection("Material");
  prm.declare_entry("Model", "drucker-prager", Selection("drucker-prager|elastic"),
                    "Constitutive model: elastic-perfectly plastic Drucker-Prager, or linear "
                    "elastic only (an elastic run skips the return mapping).");
  prm.declare_entry("Elastic constants", "E and nu", Selection("E and nu|K and G"),
                    "Which pair of isotropic elastic constants the section gives: Young's "
                    "modulus and Poisson's ratio, or the bulk and shear moduli (then 'Young's "
                    "modulus' and 'Poisson's ratio' are ignored).");
  prm.declare_entry("Young's modulus (MPa)", "100", Double(0),
                    "Young's modulus E of the bulk rubble pile [MPa]. Failure distances of a "
                    "perfectly plastic body do not depend on it; displacements do.");
  prm.declare_entry("Poisson's ratio", "0.25", Double(-1, 0.5),
                    "Poisson's ratio nu [-], -1 < nu < 0.5.");
  prm.declare_entry("Bulk modulus (MPa)", "0", Double(0),
                    "Bulk modulus K [MPa], > 0; read only when 'Elastic constants' is 'K and G'.");
  prm.declare_entry("Shear modulus (MPa)", "0", Double(0),
                    "Shear modulus G [MPa], > 0; read only when 'Elastic constants' is 'K and G'.");
  prm.declare_entry("Cohesion (kPa)", "0", Double(0),
                    "Bulk cohesion C [kPa]. The paper studies 0, 0.4 and 40 kPa.");
  prm.declare_entry("Friction angle (deg)", "35", Double(0, 90),
                    "Angle of internal friction phi [deg], 0 <= phi < 90. The paper uses 35.");
  prm.declare_entry("Dilatancy angle (deg)", "associated", dealii::Patterns::Anything(),
                    "Dilatancy angle psi [deg], 0 <= psi <= phi, or 'associated' for psi = phi. "
                    "psi < phi gives non-associated flow and a non-symmetric tangent.");
  prm.declare_entry("Drucker-Prager matching", "outer",
                    Selection("outer|inner|plane strain|native"),
                    "How the cone is matched to Mohr-Coulomb (C, phi): 'outer' through the "
                    "compression meridian (the paper's k and s, comparable with the Holsapple "
                    "limits; overstates strength on the extension meridian, the state at a free "
                    "surface), 'inner' through the extension meridian, 'plane strain', or "
                    "'native' (k and s below).");
  prm.declare_entry("Native k (kPa)", "0", Double(0),
                    "Cone constant k [kPa] of f = sqrt(J2) + s I1 - k; matching 'native' only.");
  prm.declare_entry("Native s", "0", Double(0),
                    "Cone constant s [-] of f = sqrt(J2) + s I1 - k; matching 'native' only.");
  prm.declare_entry("Tension cutoff", "false", Bool(),
                    "Limit the mean stress I1/3 to 'Tension cutoff mean stress'.");
  prm.declare_entry("Tension cutoff mean stress (kPa)", "0", Double(),
                    "Largest admissible mean stress I1/3 [kPa] when the tension cut-off is on.");
  prm.declare_entry("Cohesion softening", "false", Bool(),
                    "Let cohesion decrease linearly with accumulated plastic strain to the "
                    "residual value (the contact network weakens as it deforms). Results then "
                    "depend on the mesh size: no regularisation is applied.");
  prm.declare_entry("Residual cohesion (kPa)", "0", Double(0),
                    "Cohesion [kPa] reached at the softening plastic strain.");
  prm.declare_entry("Softening plastic strain", "0.01", Double(0),
                    "Accumulated equivalent plastic strain [-] at which cohesion is residual.");
  prm.leave_subsection();
}

void MaterialParameters::parse_parameters(dealii::ParameterHandler &prm) {
  prm.enter_subsection("Material");
  model = prm.get("Model");
  bulk_shear_input = prm.get("Elastic constants") == "K and G";
  if (bulk_shear_input) {
    const double K = prm.get_double("Bulk modulus (MPa)") * 1e6;
    const double G = prm.get_double("Shear modulus (MPa)") * 1e6;
    if (!(K > 0) || !std::isfinite(K) || !(G > 0) || !std::isfinite(G)) {
      prm.leave_subsection();
      throw InputError(
          std::string("Material/") +
          (!(K > 0) || !std::isfinite(K) ? "Bulk modulus (MPa)" : "Shear modulus (MPa)") +
          " must be > 0 when Elastic constants = K and G");
    }
    // E = 9KG/(3K + G), nu = (3K - 2G)/(2(3K + G)): any K, G > 0 give E > 0, -1 < nu < 0.5.
    youngs_modulus = 9 * K * G / (3 * K + G);
    poisson_ratio = (3 * K - 2 * G) / (2 * (3 * K + G));
  } else {
    youngs_modulus = prm.get_double("Young's modulus (MPa)") * 1e6;
    poisson_ratio = prm.get_double("Poisson's ratio");
  }
  cohesion = prm.get_double("Cohesion (kPa)") * 1e3;
  friction_angle = prm.get_double("Friction angle (deg)") * deg;
  const std::string psi = prm.get("Dilatancy angle (deg)");
  if (psi == "associated") {
    associated = true;
    dilatancy_angle = friction_angle;
  } else {
    try {
      std::size_t used = 0;
      dilatancy_angle = std::stod(psi, &used) * deg;
      if (used != psi.size())
        throw std::invalid_argument(psi);
    } catch (const std::exception &) {
      prm.leave_subsection();
      throw InputError("Material/Dilatancy angle (deg): '" + psi +
                       "' is neither a number nor 'associated'");
    }
    associated = std::abs(dilatancy_angle - friction_angle) < 1e-12;
  }
  matching = parse_cone_matching(prm.get("Drucker-Prager matching"));
  native_k = prm.get_double("Native k (kPa)") * 1e3;
  native_s = prm.get_double("Native s");
  tension_cutoff = prm.get_bool("Tension cutoff");
  tension_cutoff_mean_stress = prm.get_double("Tension cutoff mean stress (kPa)") * 1e3;
  softening = prm.get_bool("Cohesion softening");
  residual_cohesion = prm.get_double("Residual cohesion (kPa)") * 1e3;
  softening_plastic_strain = prm.get_double("Softening plastic strain");
  prm.leave_subsection();
  validate();
}

void MaterialParameters::validate() const {
  auto fail = [](const std::string &what) { throw InputError("Material/" + what); };
  if (!(youngs_modulus > 0) || !std::isfinite(youngs_modulus))
    fail("Young's modulus (MPa) must be > 0");
  if (!(poisson_ratio > -1 && poisson_ratio < 0.5))
    fail("Poisson's ratio must lie in (-1, 0.5); 0.5 is incompressible and not supported");
  if (!(cohesion >= 0))
    fail("Cohesion (kPa) must be >= 0");
  if (!(friction_angle >= 0 && friction_angle < M_PI / 2))
    fail("Friction angle (deg) must lie in [0, 90)");
  if (!(dilatancy_angle >= 0 && dilatancy_angle <= friction_angle + 1e-12))
    fail("Dilatancy angle (deg) must lie in [0, friction angle]");
  if (matching == ConeMatching::native && !(native_k >= 0 && native_s >= 0))
    fail("Native k (kPa) and Native s must be >= 0");
  if (softening && !(residual_cohesion <= cohesion))
    fail("Residual cohesion (kPa) must not exceed Cohesion (kPa)");
  if (softening && !(softening_plastic_strain > 0))
    fail("Softening plastic strain must be > 0");
}

} // namespace roche::materials
