#include "solver/orbit_stepper.h"

#include "base/errors.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace roche::solver {

namespace {
constexpr unsigned max_ramp_halvings = 6;
} // namespace

OrbitStepper::OrbitStepper(EquilibriumProblem &problem, const OrbitParameters &parameters,
                           double primary_radius)
    : problem(problem)
    , parameters(parameters)
    , primary_radius(primary_radius) {}

double OrbitStepper::load_parameter(double distance) const {
  return std::pow(primary_radius / distance, 3);
}

StepRecord OrbitStepper::attempt(StepperState &state, const std::string &phase, double distance,
                                 double load_factor) {
  StepRecord record;
  record.index = state.next_index++;
  record.phase = phase;
  record.distance = distance;
  record.load_factor = load_factor;
  const auto start = std::chrono::steady_clock::now();
  record.result = problem.solve_at(distance, load_factor);
  record.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!std::isfinite(record.result.displacement_increment_norm) ||
      !std::isfinite(record.result.max_utilisation)) {
    record.result.converged = false;
    record.result.failure_reason = "non-finite solution";
  }
  return record;
}

bool OrbitStepper::ramp(StepperState &state, const StepCallback &on_step) {
  const double d0 = parameters.start_distance * primary_radius;
  double factor = 0;
  double increment = 1.0 / parameters.ramp_increments;
  unsigned halvings = 0;
  while (factor < 1.0 - 1e-12) {
    const double next = std::min(1.0, factor + increment);
    StepRecord record = attempt(state, "ramp", d0, next);
    if (record.result.converged) {
      problem.commit();
      record.accepted = true;
      factor = next;
      // f_p with the full load at d0 is the reference for onset.
      state.fp_after_ramp = state.fp_last = record.result.plastic_volume_fraction;
      on_step(record, state);
    } else {
      problem.rollback();
      on_step(record, state);
      if (++halvings > max_ramp_halvings) {
        state.finished = true;
        state.first_failed = d0;
        state.collapse_criterion = "no equilibrium at the start distance: the load ramp failed at "
                                   "load factor " +
                                   std::to_string(next) + " (" + record.result.failure_reason + ")";
        return false;
      }
      increment /= 2;
    }
  }
  state.ramp_done = true;
  state.distance = d0;
  state.step = parameters.step * primary_radius;
  state.last_load_parameter = load_parameter(d0);
  return true;
}

void OrbitStepper::refine_onset(StepperState &state, double inner, double outer,
                                double excess_inner, const StepCallback &on_step) {
  // f_p has crossed the threshold between `outer` (committed, below) and `inner` (above).
  // The excess e(d) = f_p - f_p(ramp) - threshold is smooth in d, so the linear interpolation
  // of e between the bracket ends is close to the crossing: trial solves just outside and
  // then just inside that estimate usually close the bracket in two solves (plain bisection
  // needs about log2(step / tolerance), e.g. 7). A trial that shrinks the bracket by less than
  // half is followed by a bisection, so the worst case stays that of bisection. Trials are
  // solved from the committed state and discarded.
  const double tolerance = parameters.minimum_step * primary_radius;
  double excess_outer = state.fp_last - state.fp_after_ramp - parameters.onset_threshold;
  bool interpolate = excess_inner > 0 && excess_outer <= 0;
  bool aim_outside = true;
  while (outer - inner > tolerance) {
    const double width = outer - inner;
    double middle = 0.5 * (inner + outer);
    if (interpolate) {
      const double estimate =
          outer + (inner - outer) * (-excess_outer) / (excess_inner - excess_outer);
      const double offset = (aim_outside ? 0.45 : -0.45) * tolerance;
      middle = std::clamp(estimate + offset, inner + 0.05 * width, outer - 0.05 * width);
    }
    StepRecord record = attempt(state, "onset-bisection", middle, 1.0);
    problem.rollback();
    on_step(record, state);
    const double excess =
        record.result.plastic_volume_fraction - state.fp_after_ramp - parameters.onset_threshold;
    bool above = true; // no equilibrium there: certainly past onset
    if (record.result.converged)
      above = excess > 0;
    if (above) {
      inner = middle;
      excess_inner = record.result.converged ? excess : excess_inner;
      aim_outside = true;
    } else {
      outer = middle;
      excess_outer = excess;
      aim_outside = false;
    }
    interpolate = record.result.converged && outer - inner <= 0.5 * width;
  }
  state.onset_distance = inner;
  state.onset_upper_bound = outer;
}

void OrbitStepper::aim_at_compliance_divergence(StepperState &state, double committed_before,
                                                double ratio) const {
  // Near collapse ln(compliance) grows almost linearly as d decreases: extrapolating it through
  // the last two accepted steps predicts where the ratio reaches the divergence factor. Aim the
  // next step just outside that distance and the one after just inside it, so the collapse is
  // bracketed to the tolerance in two solves instead of a run of halvings (each near-collapse
  // solve is the most expensive of the run). A wrong prediction costs nothing extra: the step
  // only ever shortens, and failures still halve it.
  const double previous_ratio =
      state.previous_distance == committed_before ? state.previous_compliance_ratio : 0;
  state.previous_distance = state.distance;
  state.previous_compliance_ratio = ratio;
  const double divergence = parameters.compliance_divergence;
  const double min_step = parameters.minimum_step * primary_radius;
  if (!(previous_ratio > 0) || !(ratio > previous_ratio) || ratio < 0.2 * divergence ||
      ratio >= divergence)
    return;
  const double slope = std::log(ratio / previous_ratio) / (committed_before - state.distance);
  const double gap = std::log(divergence / ratio) / slope; // predicted distance to divergence
  if (!std::isfinite(gap) || gap >= state.step)
    return;
  const double aimed = gap > 1.45 * min_step ? gap - 0.45 * min_step : min_step;
  state.step = std::max(min_step, std::min(state.step, aimed));
}

StepperState OrbitStepper::run(const StepCallback &on_step, StepperState state) {
  if (state.finished)
    return state;
  if (!state.ramp_done) {
    if (!ramp(state, on_step))
      return state;
  }
  const double d_end = parameters.end_distance * primary_radius;
  const double min_step = parameters.minimum_step * primary_radius;
  const double max_step = parameters.maximum_step * primary_radius;

  while (!state.finished) {
    if (state.distance <= d_end * (1 + 1e-12)) {
      state.finished = true;
      state.collapse_criterion = "no collapse down to the end distance";
      break;
    }
    double target = std::max(d_end, state.distance - state.step);
    if (state.diverged_distance && target <= *state.diverged_distance * (1 + 1e-12))
      target = 0.5 * (state.distance + *state.diverged_distance);
    StepRecord record = attempt(state, "step", target, 1.0);
    bool accept = record.result.converged;
    if (accept) {
      const double dlambda = load_parameter(target) - state.last_load_parameter;
      const double compliance = record.result.displacement_increment_norm / dlambda;
      if (state.reference_compliance <= 0)
        state.reference_compliance = compliance;
      record.compliance_ratio =
          state.reference_compliance > 0 ? compliance / state.reference_compliance : 1.0;
      if (record.compliance_ratio > parameters.compliance_divergence) {
        accept = false;
        record.result.failure_reason = "incremental compliance diverged (ratio " +
                                       std::to_string(record.compliance_ratio) + ")";
      }
    }
    if (!accept) {
      problem.rollback();
      if (record.result.converged) // converged, but the compliance diverged
        state.diverged_distance = target;
      on_step(record, state);
      if (state.step <= min_step * (1 + 1e-9) || state.distance - target <= min_step * (1 + 1e-9)) {
        state.finished = true;
        state.last_converged = state.distance;
        state.first_failed = target;
        state.collapse_criterion =
            record.result.converged
                ? record.result.failure_reason + " at the minimum step"
                : "Newton failed at the minimum step (" + record.result.failure_reason + ")";
        break;
      }
      state.step = std::max(min_step, 0.5 * (state.distance - target));
      continue;
    }

    const bool crosses_onset =
        !state.onset_distance &&
        record.result.plastic_volume_fraction - state.fp_after_ramp > parameters.onset_threshold;
    if (crosses_onset && parameters.refine_onset && state.distance - target > min_step) {
      problem.rollback();
      refine_onset(state, target, state.distance,
                   record.result.plastic_volume_fraction - state.fp_after_ramp -
                       parameters.onset_threshold,
                   on_step);
      // Re-solve the accepted step from the committed state (the bisection discarded it).
      record = attempt(state, "step", target, 1.0);
      if (!record.result.converged) {
        problem.rollback();
        on_step(record, state);
        state.step = std::max(min_step, 0.5 * state.step);
        continue;
      }
    } else if (crosses_onset) {
      state.onset_distance = target;
      state.onset_upper_bound = state.distance;
    }

    problem.commit();
    record.accepted = true;
    const double growth = record.result.plastic_volume_fraction - state.fp_last;
    state.fp_last = record.result.plastic_volume_fraction;
    const double committed_before = state.distance;
    state.distance = target;
    state.last_load_parameter = load_parameter(target);
    // Adapt: shorten when the plastic zone grows fast or the compliance jumps (approaching
    // collapse), lengthen while neither changes much.
    const double compliance_growth = record.compliance_ratio / state.last_compliance_ratio;
    state.last_compliance_ratio = std::max(record.compliance_ratio, 1e-12);
    if (growth > parameters.target_plastic_growth || compliance_growth > 1.5)
      state.step = std::max(min_step, 0.5 * state.step);
    else if (growth < 0.25 * parameters.target_plastic_growth && compliance_growth < 1.1)
      state.step = std::min(max_step, 1.5 * state.step);
    aim_at_compliance_divergence(state, committed_before, record.compliance_ratio);
    if (state.diverged_distance &&
        state.distance - *state.diverged_distance <= min_step * (1 + 1e-9)) {
      // Bracketed to the tolerance: no need to try the diverged distance again.
      state.finished = true;
      state.last_converged = state.distance;
      state.first_failed = *state.diverged_distance;
      state.collapse_criterion = "incremental compliance diverged within the collapse tolerance";
    }
    on_step(record, state);
  }
  return state;
}

} // namespace roche::solver
