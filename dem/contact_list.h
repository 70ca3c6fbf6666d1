#pragma once
// Fine search and contact forces: a Verlet list of candidate pairs (broad search with a skin),
// rebuilt only when some particle has moved more than half the skin, holding the spring history
// of every contact and the pair's coefficients (dem/contact_model.h: computed at each build and
// whenever the contact parameters change, not every step); each step tests the candidates for
// overlap and evaluates the contact law. The pairs are split into a fixed number of blocks
// (two: the machine this runs on has two cores); each block adds its pairs' forces, in pair
// order, into its own per-particle sums (the first block into the caller's arrays, the second
// into a buffer), and the particle's sum is block 0 + block 1. A thread takes whole blocks, so
// results do not depend on the number of threads, and no per-pair results are stored and read
// back. (The first version stored every pair's result and
// gathered per particle through index lists: at 5500 particles that gather cost a fifth of the
// contact law itself.)
#include "dem/broad_search.h"
#include "dem/contact_model.h"

#include <cstdint>
#include <vector>

namespace roche::dem {

class ContactList {
public:
  /// skin [m]: extra distance at which pairs are kept as candidates.
  explicit ContactList(double skin = 0)
      : skin_(skin) {}
  void set_skin(double skin) { skin_ = skin; }
  double skin() const { return skin_; }

  /// True if the list must be rebuilt: never built, an included particle moved more than half
  /// the skin since the last build, or the set of included particles changed.
  bool needs_rebuild(const Particles &p, const std::vector<std::uint8_t> &include) const;
  /// The same test for one particle (for callers that fuse it into their own loop over the
  /// particles); only meaningful if built_for(p.size()).
  bool particle_moved(std::size_t i, const Vec3 &x, bool included) const {
    if (included != static_cast<bool>(include_at_build_[i]))
      return true;
    return included && (x - x_at_build_[i]).squaredNorm() > 0.25 * skin_ * skin_;
  }
  bool built_for(std::size_t n) const { return built_ && x_at_build_.size() == n; }
  /// Rebuild the candidates among included particles, keeping the history of contacts that
  /// persist.
  void rebuild(const Particles &p, const std::vector<std::uint8_t> &include);
  /// Forget all spring histories (e.g. after the particles were moved by hand).
  void reset_history();
  /// Recompute the pair coefficients at the next evaluation (masses or radii changed by hand).
  void invalidate_coefficients() { coefficients_valid_ = false; }

  /// Evaluate all contacts for a step dt (springs advance by the relative motion over dt) and
  /// add forces and torques to `force`, `torque` (sized to the particle count, not cleared).
  /// `vd`, `wd`: velocities and spins for the dashpots (null: those of `p`).
  void add_forces(const ContactParameters &cp, const Particles &p, double dt,
                  std::vector<Vec3> &force, std::vector<Vec3> &torque,
                  const std::vector<Vec3> *vd = nullptr, const std::vector<Vec3> *wd = nullptr);
  /// The two halves of add_forces(), separately (so each can be timed): the contact law of
  /// every candidate, summed per block of pairs, then the blocks' sums added per particle.
  /// The first block's sums go straight into `force`, `torque` (sized to the particle count);
  /// gather() then adds the second block's.
  void compute_pair_forces(const ContactParameters &cp, const Particles &p, double dt,
                           std::vector<Vec3> &force, std::vector<Vec3> &torque,
                           const std::vector<Vec3> *vd = nullptr,
                           const std::vector<Vec3> *wd = nullptr);
  void gather(std::vector<Vec3> &force, std::vector<Vec3> &torque) const;

  std::size_t n_candidates() const { return pairs_.size(); }
  const std::vector<Pair> &pairs() const { return pairs_; }
  const std::vector<ContactState> &states() const { return states_; }
  /// Overlap of each candidate at the last add_forces() [m] (negative: apart).
  const std::vector<double> &overlaps() const { return overlap_; }
  /// Number of touching pairs at the last add_forces().
  std::size_t n_touching() const;
  std::size_t n_rebuilds() const { return n_rebuilds_; }

  /// What the list carries from one step to the next (a checkpoint, dem/checkpoint.h). The
  /// pair coefficients and the second block's sums are not part of it: the next evaluation
  /// recomputes them, bit for bit, from the particles.
  struct State {
    bool built = false;
    std::vector<Pair> pairs;
    std::vector<ContactState> states;
    std::vector<double> overlaps;
    std::vector<Vec3> x_at_build;
    std::vector<std::uint8_t> include_at_build;
    std::size_t n_rebuilds = 0;
  };
  State state() const;
  void restore(State s);

private:
  void update_coefficients(const ContactParameters &cp, const Particles &p);

  double skin_;
  bool built_ = false;
  std::vector<Pair> pairs_;
  std::vector<ContactState> states_;
  std::vector<double> overlap_;
  static constexpr int n_blocks = 2;
  std::vector<Vec3> block_force_, block_torque_; // the second block's sums
  std::vector<PairCoefficients> coefficients_;
  ContactParameters coefficient_parameters_; // the parameters coefficients_ were computed with
  bool coefficients_valid_ = false;
  std::vector<Vec3> x_at_build_;
  std::vector<std::uint8_t> include_at_build_;
  std::size_t n_rebuilds_ = 0;
};

} // namespace roche::dem
