#include "solver/newton_solver.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace roche::solver {

namespace {

/// The prediction is kept unless its residual exceeds that of the committed start by more than
/// this factor: near collapse the guess is closer to the solution although points pushed past
/// the cone raise ||R|| (4 km DEEVE run: slack 1 -> 3 cut the Newton iterations of the last 12
/// attempts from 46 to 33).
constexpr double predictor_residual_slack = 3;
/// Converged on a stagnated residual: the increment is below increment_tolerance ||u|| and the
/// residual within this factor of the target.
constexpr double stagnated_residual_factor = 100;
/// The linear solve stops at a tenth of the Newton target at the latest: solving further cannot
/// lower the next Newton residual.
constexpr double linear_target_fraction = 0.1;
/// Eisenstat & Walker (1996), choice 2: forcing = gamma (r_k / r_{k-1})^alpha, with the
/// safeguard gamma forcing_{k-1}^alpha when that exceeds `ew_safeguard_threshold`.
constexpr double ew_gamma = 0.5;
constexpr double ew_safeguard_threshold = 0.1;
/// Line search: sufficient decrease ||R(u + alpha du)|| < (1 - c alpha) ||R(u)||, halving alpha.
constexpr double armijo_constant = 1e-4;
constexpr double backtracking_factor = 0.5;

} // namespace

double NewtonSolver::start(NewtonSystem &system, Vector &u, const NewtonPrediction &prediction,
                           bool &all_elastic, SolveResult &result) const {
  double r = system.evaluate_residual(u, all_elastic);
  // Secant predictor: along a monotone load path the displacement change is close to the
  // previous one scaled by the load change, so most of the plastic zone's growth is predicted
  // instead of found by Newton.
  if (prediction.guess == nullptr)
    return r;
  bool guess_elastic = false;
  const double r_guess = system.evaluate_residual(*prediction.guess, guess_elastic);
  if (std::isfinite(r_guess) && r_guess < predictor_residual_slack * r) {
    u = *prediction.guess;
    all_elastic = guess_elastic;
    result.predictor_factor = prediction.factor;
    return r_guess;
  }
  return system.evaluate_residual(u, all_elastic); // trial states back at u_committed
}

double NewtonSolver::linear_tolerance(unsigned it, double r, double previous_r, bool all_elastic,
                                      bool symmetric, double &forcing) const {
  // Inexact Newton (Eisenstat & Walker 1996, choice 2 with gamma = 0.5, alpha = 2, and their
  // safeguard): while the residual falls slowly, an accurate linear solve is wasted. Every
  // point elastic: the problem is linear there, one accurate solve finishes it. Non-symmetric
  // tangents (non-associated flow, GMRES) keep accurate solves: with inexact ones Newton
  // stalled at a relative residual of 1e-3 on the psi = 0 DEEVE (hard.non_associated_psi0), a
  // false collapse at 2.037 instead of 2.022 R_M.
  const auto &prm = parameters_;
  if (!prm.adaptive_linear_tolerance || all_elastic || !symmetric)
    return prm.linear_tolerance;
  if (it > 0) {
    const double ratio = r / previous_r;
    const double safeguard = ew_gamma * forcing * forcing;
    forcing = ew_gamma * ratio * ratio;
    if (safeguard > ew_safeguard_threshold)
      forcing = std::max(forcing, safeguard);
  }
  forcing = std::min(prm.maximum_forcing, forcing);
  return std::max(prm.linear_tolerance, forcing);
}

bool NewtonSolver::line_search(NewtonSystem &system, Vector &u, const Vector &du, double &r,
                               bool &all_elastic, bool previous_nonmonotone,
                               NewtonIteration &entry) const {
  // Backtracking on ||R||. ||R|| is not a merit function Newton must decrease at every step
  // (at the start of a load step the points at yield give an elastic tangent, whose full step
  // may raise ||R|| before Newton converges): if no trial decreases it, the full step is taken
  // once, but not twice in a row.
  const auto &prm = parameters_;
  double alpha = 1;
  const Vector from(u);
  for (unsigned ls = 0; ls <= (prm.line_search ? prm.max_line_search_steps : 0); ++ls) {
    u = from;
    u.add(alpha, du);
    bool elastic_now = false;
    const double r_try = system.evaluate_residual(u, elastic_now);
    if (!prm.line_search || (std::isfinite(r_try) && r_try < (1 - armijo_constant * alpha) * r)) {
      r = r_try;
      all_elastic = elastic_now;
      entry.step_length = alpha;
      return true;
    }
    alpha *= backtracking_factor;
  }
  if (previous_nonmonotone)
    return false;
  u = from;
  u.add(1.0, du);
  bool elastic_now = false;
  const double r_full = system.evaluate_residual(u, elastic_now);
  if (!std::isfinite(r_full))
    return false;
  r = r_full;
  all_elastic = elastic_now;
  entry.step_length = 1;
  entry.nonmonotone = true;
  return true;
}

void NewtonSolver::solve(NewtonSystem &system, Vector &u, const NewtonPrediction &prediction,
                         double load_norm, Vector &du, SolveResult &result) {
  const auto &prm = parameters_;
  double t0 = MPI_Wtime();
  bool all_elastic = false;
  double r = start(system, u, prediction, all_elastic, result);
  result.assembly_time += MPI_Wtime() - t0;
  const double reference =
      load_norm > 0 ? load_norm : std::max(r, std::numeric_limits<double>::min());
  const double target = prm.residual_tolerance * reference;
  double last_increment = std::numeric_limits<double>::infinity();
  double previous_residual = 0, forcing = prm.maximum_forcing;
  bool last_step_nonmonotone = false;
  std::string method;

  for (unsigned it = 0;; ++it) {
    NewtonIteration entry;
    entry.iteration = it;
    entry.residual = r;
    entry.relative_residual = r / reference;
    if (!std::isfinite(r)) {
      result.failure_reason = "non-finite residual at Newton iteration " + std::to_string(it);
      result.history.push_back(entry);
      break;
    }
    if (r <= target) {
      result.converged = true;
      result.convergence_criterion = "residual";
      result.history.push_back(entry);
      break;
    }
    const double u_norm = u.l2_norm();
    if (it > 0 && last_increment <= prm.increment_tolerance * u_norm &&
        r <= stagnated_residual_factor * target) {
      result.converged = true;
      result.convergence_criterion = "increment (stagnated residual)";
      result.history.push_back(entry);
      break;
    }
    if (it >= prm.max_newton_iterations) {
      result.failure_reason = "no convergence in " + std::to_string(it) +
                              " Newton iterations (relative residual " +
                              std::to_string(r / reference) + ")";
      result.history.push_back(entry);
      break;
    }

    t0 = MPI_Wtime();
    const bool reuse = tangent_valid_ && tangent_elastic_ && all_elastic;
    if (!reuse) {
      system.assemble_tangent();
      tangent_valid_ = true;
      tangent_elastic_ = all_elastic; // the tangent is that of the last residual's state
    }
    entry.tangent_reused = reuse;
    result.assembly_time += MPI_Wtime() - t0;

    t0 = MPI_Wtime();
    const double rtol = linear_tolerance(it, r, previous_residual, all_elastic,
                                         system.symmetric_tangent(), forcing);
    const LinearSolveReport report =
        system.solve_tangent(!reuse, rtol, linear_target_fraction * target, it > 0, du);
    result.solve_time += MPI_Wtime() - t0;
    entry.linear_iterations = report.iterations;
    result.linear_iterations += report.iterations;
    method = report.method;
    if (!report.converged) {
      result.failure_reason = "linear solver (" + report.method + ") failed: " + report.failure;
      result.history.push_back(entry);
      break;
    }

    t0 = MPI_Wtime();
    const double du_norm = du.l2_norm();
    const bool accepted = line_search(system, u, du, r, all_elastic, last_step_nonmonotone, entry);
    last_step_nonmonotone = entry.nonmonotone;
    result.assembly_time += MPI_Wtime() - t0;
    if (!accepted) {
      result.failure_reason = "line search: the residual did not decrease in " +
                              std::to_string(prm.max_line_search_steps + 1) +
                              " trials (after a non-decreasing full step)";
      result.history.push_back(entry);
      break;
    }
    previous_residual = entry.residual;
    entry.increment = entry.step_length * du_norm;
    last_increment = entry.increment;
    result.history.push_back(entry);
  }
  if (!method.empty())
    result.linear_solver = method;
  result.newton_iterations = result.history.empty() ? 0 : result.history.back().iteration;
  result.final_residual = result.history.empty() ? 0 : result.history.back().relative_residual;
}

} // namespace roche::solver
