#pragma once
// Error bars of the FE distances in summary.json (docs/run.md#error-bars): d_onset_error_RM,
// d_yield_error_RM, d_collapse_error_RM. Each is the half-width of the bracket the stepper
// located it in, plus - with Accuracy/Error estimate = two-mesh - the Richardson estimate of the
// discretisation error from the same run on a mesh `refinement_ratio` times coarser:
//   e = |d_fine - d_coarse| / (r^p - 1),
// with the observed order p of the refinement study (docs/performance.md §3) for that distance.
// An estimate, not a bound: it assumes both meshes are in the asymptotic range.
#include "app/json.h"

namespace roche::app {

/// Orders of convergence assumed per distance: collapse 2 (measured 2.0 on the real shape);
/// onset and yield 1 (a conservative order where the study measured none reliably).
struct ConvergenceOrders {
  double collapse = 2;
  double onset = 1;
  double yield = 1;
};

/// The refinement ratio of the coarse mesh of a two-mesh estimate.
constexpr double two_mesh_refinement_ratio = 1.4142135623730951;

/// Sets the three error keys and "error_estimate" (method, coarse mesh, orders, the coarse
/// distances) in `summary`; `coarse` is the summary of the coarse run, or null for the
/// bracket-only estimate.
void add_error_estimates(Json &summary, const Json *coarse, double refinement_ratio,
                         const ConvergenceOrders &orders = {});

} // namespace roche::app
