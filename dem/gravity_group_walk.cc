// The grouped tree walk of dem/gravity_tree.h (Barnes 1990): one walk per group of nearby
// particles builds one list of accepted cells and one of particles to sum directly; every
// member then sums both lists. The walk, which dominates a per-particle walk's cost (node loads
// and branches for ~100 nodes per target), is shared by the group, and the sums run over
// contiguous lists.
//
// Criterion: a cell is accepted for the group only if it would be accepted for the group's
// nearest possible point: with the group's centre c and radius b (largest member distance from
// c), distance r_g = |com - c| - b must exceed the cell's opening distance, and r_g - b_max must
// exceed the largest member radius plus the cell's (softening). Every member is at least r_g
// from the cell's centre of mass, so each member's interactions are at least as refined as the
// per-particle walk would make them, and the error does not grow.
#include "dem/gravity_tree.h"

#include <algorithm>
#include <cmath>

namespace roche::dem {

std::vector<std::int32_t> GravityTree::groups(unsigned size) const {
  std::vector<std::int32_t> out;
  if (nodes_.empty())
    return out;
  std::vector<std::int32_t> stack{0};
  while (!stack.empty()) {
    const auto k = stack.back();
    stack.pop_back();
    const Node &node = nodes_[k];
    if (node.leaf || node.end - node.begin <= size) {
      out.push_back(k);
      continue;
    }
    for (int c = 7; c >= 0; --c)
      if (node.child[c] >= 0)
        stack.push_back(node.child[c]);
  }
  // In tree order: consecutive groups are neighbours in space (cache friendly).
  std::sort(out.begin(), out.end(),
            [&](std::int32_t a, std::int32_t b) { return nodes_[a].begin < nodes_[b].begin; });
  return out;
}

void GravityTree::accelerations_grouped(const Particles &p, std::vector<Vec3> &acc) const {
  acc.assign(p.size(), Vec3::Zero());
  if (nodes_.empty())
    return;
  const auto heads = groups(std::max(1u, settings_.group_size));
  const bool quad = settings_.multipole_order >= 2;
  const double G = settings_.G;
  const long long ng = static_cast<long long>(heads.size());
#pragma omp parallel if (ng > 8)
  {
    std::vector<std::int32_t> stack;
    // The group's interaction lists, copied into contiguous arrays (structure of arrays) so the
    // sums over them stream through memory and vectorise.
    std::vector<double> cx, cy, cz, cm, q0, q1, q2, q3, q4, q5; // accepted cells
    std::vector<double> px, py, pz, pm, pr;                     // particles summed directly
    std::vector<std::uint32_t> pid;
#pragma omp for schedule(dynamic, 4)
    for (long long g = 0; g < ng; ++g) {
      const Node &head = nodes_[heads[g]];
      // The group's centre (of its bounding box), radius and largest particle.
      Vec3 lo = p.x[order_[head.begin]], hi = lo;
      double r_probe = 0;
      for (auto k = head.begin; k < head.end; ++k) {
        const auto i = order_[k];
        lo = lo.cwiseMin(p.x[i]);
        hi = hi.cwiseMax(p.x[i]);
        r_probe = std::max(r_probe, p.radius[i]);
      }
      const Vec3 c = 0.5 * (lo + hi);
      double b = 0;
      for (auto k = head.begin; k < head.end; ++k)
        b = std::max(b, (p.x[order_[k]] - c).norm());

      for (auto *v : {&cx, &cy, &cz, &cm, &q0, &q1, &q2, &q3, &q4, &q5, &px, &py, &pz, &pm, &pr})
        v->clear();
      pid.clear();
      stack.assign(1, 0);
      while (!stack.empty()) {
        const std::int32_t k = stack.back();
        stack.pop_back();
        const Node &node = nodes_[k];
        const double r = (node.com - c).norm() - b; // nearest member's distance, at least
        if (r > node.open && r - node.bmax > r_probe + node.rmax) {
          cx.push_back(node.com[0]);
          cy.push_back(node.com[1]);
          cz.push_back(node.com[2]);
          cm.push_back(node.mass);
          q0.push_back(node.q[0]);
          q1.push_back(node.q[1]);
          q2.push_back(node.q[2]);
          q3.push_back(node.q[3]);
          q4.push_back(node.q[4]);
          q5.push_back(node.q[5]);
          continue;
        }
        if (node.leaf) {
          for (auto m = node.begin; m < node.end; ++m) {
            const auto j = order_[m];
            px.push_back(p.x[j][0]);
            py.push_back(p.x[j][1]);
            pz.push_back(p.x[j][2]);
            pm.push_back(p.mass[j]);
            pr.push_back(p.radius[j]);
            pid.push_back(j);
          }
          continue;
        }
        for (int ch = 7; ch >= 0; --ch)
          if (node.child[ch] >= 0)
            stack.push_back(node.child[ch]);
      }

      const int nc = static_cast<int>(cx.size()), np = static_cast<int>(px.size());
      for (auto t = head.begin; t < head.end; ++t) {
        const auto i = order_[t];
        const double x = p.x[i][0], y = p.x[i][1], z = p.x[i][2];
        double ax = 0, ay = 0, az = 0;
        if (quad) {
#pragma omp simd reduction(+ : ax, ay, az)
          for (int k = 0; k < nc; ++k) {
            const double dx = x - cx[k], dy = y - cy[k], dz = z - cz[k]; // cell -> target
            const double r2 = dx * dx + dy * dy + dz * dz;
            const double inv_r2 = 1.0 / r2;
            const double inv_r3 = inv_r2 / std::sqrt(r2);
            const double inv_r5 = inv_r3 * inv_r2;
            const double qx = q0[k] * dx + q3[k] * dy + q4[k] * dz;
            const double qy = q3[k] * dx + q1[k] * dy + q5[k] * dz;
            const double qz = q4[k] * dx + q5[k] * dy + q2[k] * dz;
            const double s = 2.5 * (dx * qx + dy * qy + dz * qz) * inv_r5 * inv_r2;
            const double mono = cm[k] * inv_r3;
            ax += -mono * dx + inv_r5 * qx - s * dx;
            ay += -mono * dy + inv_r5 * qy - s * dy;
            az += -mono * dz + inv_r5 * qz - s * dz;
          }
        } else {
#pragma omp simd reduction(+ : ax, ay, az)
          for (int k = 0; k < nc; ++k) {
            const double dx = x - cx[k], dy = y - cy[k], dz = z - cz[k];
            const double r2 = dx * dx + dy * dy + dz * dz;
            const double mono = cm[k] / (r2 * std::sqrt(r2));
            ax -= mono * dx;
            ay -= mono * dy;
            az -= mono * dz;
          }
        }
        const double ri = p.radius[i];
#pragma omp simd reduction(+ : ax, ay, az)
        for (int k = 0; k < np; ++k) {
          const double dx = px[k] - x, dy = py[k] - y, dz = pz[k] - z; // target -> source
          const double r2 = dx * dx + dy * dy + dz * dz;
          const double s = ri + pr[k];
          const double s2 = s * s;
          // The softened pair law of dem/gravity.h, branch-free; the target itself (r2 = 0)
          // contributes nothing since its separation vector is zero.
          const double f = r2 >= s2 ? 1.0 / (r2 * std::sqrt(r2)) : 1.0 / (s2 * s);
          const double w = pm[k] * f;
          ax += w * dx;
          ay += w * dy;
          az += w * dz;
        }
        acc[i] = G * Vec3(ax, ay, az);
      }
    }
  }
}

} // namespace roche::dem
