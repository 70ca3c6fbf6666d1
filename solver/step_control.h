#pragma once
// The fixed factors of the orbit stepper's step control (docs/run.md#load-path). They are not
// user parameters: the user sets the step, its bounds, the target plastic growth and the collapse
// tolerance in the Orbit section (solver/orbit_parameters.h); these shape how the stepper moves
// between those bounds.
namespace roche::solver::step_control {

/// The step is multiplied by this after a failed step or when the response changes fast ...
constexpr double shrink = 0.5;
/// ... and by this while it barely changes.
constexpr double lengthen = 1.5;
/// Compliance growth per accepted step (ratio to the previous one) above which the step shrinks
constexpr double compliance_jump = 1.5;
/// ... and below which it may lengthen.
constexpr double compliance_steady = 1.1;
/// The step may lengthen while f_p grows by less than this fraction of the target growth.
constexpr double slow_plastic_growth = 0.25;
/// Floor of the compliance ratio that the next step's compliance growth is measured against.
constexpr double minimum_compliance_ratio = 1e-12;

/// A trial aimed at a predicted crossing (onset or compliance divergence) is placed this fraction
/// of the tolerance beside it, so that one trial on each side closes the bracket.
constexpr double aim_offset = 0.45;
/// Onset trials stay this fraction of the bracket width inside its ends.
constexpr double bracket_margin = 0.05;
/// The onset search interpolates again only after a trial shrank the bracket to this fraction of
/// its width (else it bisects, so the worst case stays that of bisection).
constexpr double interpolation_progress = 0.5;

/// Relative round-off allowed when a distance is compared with the end or a diverged distance ...
constexpr double distance_round_off = 1e-12;
/// ... and when a step is compared with the minimum step.
constexpr double step_round_off = 1e-9;

} // namespace roche::solver::step_control
