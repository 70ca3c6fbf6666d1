#pragma once
// Barnes-Hut octree (Barnes & Hut 1986) with monopole + quadrupole cell moments about each
// cell's centre of mass. A cell of side s is accepted for a target at distance r from its centre
// of mass when r > s / theta + |com - geometric centre| (Barnes 1994: guards against a centre
// of mass near the cell's edge) and no particle in it is within softening range
// (r - b_max > r_target + r_max,cell); otherwise it is opened, and leaves are summed directly
// with the softened pair law of dem/gravity.h.
// accelerations() walks the tree once per group of nearby particles (Barnes 1990) rather than
// once per particle (dem/gravity_group_walk.cc): the walk's cost is shared by the group, and
// the criterion, applied to the group's nearest point, is conservative for every member.
#include "dem/gravity.h"

#include <array>
#include <cstdint>
#include <vector>

namespace roche::dem {

class GravityTree {
public:
  explicit GravityTree(const GravitySettings &settings, unsigned leaf_size = 8)
      : settings_(settings)
      , leaf_size_(leaf_size) {}

  /// New settings (opening angle, multipole order, G); takes effect at the next build().
  void configure(const GravitySettings &settings) { settings_ = settings; }
  void build(const Particles &p);
  /// Accelerations of all alive particles [m s^-2] (dead particles get 0). Threaded; the
  /// result does not depend on the thread count. Grouped walk unless settings.group_size = 0.
  void accelerations(const Particles &p, std::vector<Vec3> &acc) const;
  /// The same with one walk per particle (the reference for the grouped walk).
  void accelerations_per_particle(const Particles &p, std::vector<Vec3> &acc) const;
  /// Acceleration at an arbitrary point (no particle excluded, softening with radius r_probe).
  Vec3 acceleration_at(const Particles &p, const Vec3 &x, double r_probe,
                       long long exclude = -1) const;

  std::size_t n_nodes() const { return nodes_.size(); }

private:
  struct Node {
    Vec3 com = Vec3::Zero();
    double mass = 0;
    std::array<double, 6> q{}; ///< traceless quadrupole: xx, yy, zz, xy, xz, yz
    double bmax = 0;           ///< max distance from com to a member particle centre
    double open = 0;           ///< accept at distances beyond this: side / theta + |com - centre|
    double rmax = 0;           ///< largest member radius
    std::uint32_t begin = 0, end = 0; ///< range in order_
    std::array<std::int32_t, 8> child;
    bool leaf = true;
  };
  std::int32_t build_node(const Particles &p, std::uint32_t begin, std::uint32_t end,
                          const Vec3 &centre, double half, int depth);
  /// Nodes that head the walk groups: the largest nodes with at most `size` particles.
  std::vector<std::int32_t> groups(unsigned size) const;
  void accelerations_grouped(const Particles &p, std::vector<Vec3> &acc) const;

  GravitySettings settings_;
  unsigned leaf_size_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
};

} // namespace roche::dem
