#include "dem/gravity_tree.h"

#include <algorithm>
#include <cmath>

namespace roche::dem {

namespace {
inline void add_quadrupole(std::array<double, 6> &q, double m, const Vec3 &e) {
  const double e2 = e.squaredNorm();
  q[0] += m * (3 * e[0] * e[0] - e2);
  q[1] += m * (3 * e[1] * e[1] - e2);
  q[2] += m * (3 * e[2] * e[2] - e2);
  q[3] += m * 3 * e[0] * e[1];
  q[4] += m * 3 * e[0] * e[2];
  q[5] += m * 3 * e[1] * e[2];
}
} // namespace

void GravityTree::build(const Particles &p) {
  nodes_.clear();
  order_.clear();
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (p.alive[i])
      order_.push_back(i);
  if (order_.empty())
    return;
  Vec3 lo = p.x[order_[0]], hi = lo;
  for (auto i : order_) {
    lo = lo.cwiseMin(p.x[i]);
    hi = hi.cwiseMax(p.x[i]);
  }
  const Vec3 centre = 0.5 * (lo + hi);
  const double half = 0.5 * (hi - lo).maxCoeff() * (1 + 1e-12) + 1e-9;
  nodes_.reserve(2 * order_.size() / leaf_size_ + 16);
  build_node(p, 0, static_cast<std::uint32_t>(order_.size()), centre, half, 0);
}

std::int32_t GravityTree::build_node(const Particles &p, std::uint32_t begin, std::uint32_t end,
                                     const Vec3 &centre, double half, int depth) {
  const auto index = static_cast<std::int32_t>(nodes_.size());
  nodes_.emplace_back();
  nodes_[index].begin = begin;
  nodes_[index].end = end;
  nodes_[index].child.fill(-1);

  if (end - begin > leaf_size_ && depth < 48) {
    // Partition the range into octants: by x, then y, then z.
    auto first = order_.begin() + begin, last = order_.begin() + end;
    auto split = [&](auto b, auto e, int axis) {
      return std::stable_partition(b, e,
                                   [&](std::uint32_t i) { return p.x[i][axis] < centre[axis]; });
    };
    std::array<decltype(first), 9> bounds;
    bounds[0] = first;
    bounds[8] = last;
    bounds[4] = split(first, last, 0);
    bounds[2] = split(bounds[0], bounds[4], 1);
    bounds[6] = split(bounds[4], bounds[8], 1);
    for (int k = 0; k < 8; k += 2)
      bounds[k + 1] = split(bounds[k], bounds[k + 2], 2);
    for (int o = 0; o < 8; ++o) {
      const auto b = static_cast<std::uint32_t>(bounds[o] - order_.begin());
      const auto e = static_cast<std::uint32_t>(bounds[o + 1] - order_.begin());
      if (b == e)
        continue;
      const Vec3 c =
          centre +
          0.5 * half * Vec3((o & 4) ? 1.0 : -1.0, (o & 2) ? 1.0 : -1.0, (o & 1) ? 1.0 : -1.0);
      const auto ch = build_node(p, b, e, c, 0.5 * half, depth + 1);
      nodes_[index].child[o] = ch;
    }
    nodes_[index].leaf = false;
  }

  Node &node = nodes_[index];
  const double theta = std::max(settings_.opening_angle, 1e-6);
  if (node.leaf) {
    double m = 0;
    Vec3 mc = Vec3::Zero();
    for (auto k = node.begin; k < node.end; ++k) {
      const auto i = order_[k];
      m += p.mass[i];
      mc += p.mass[i] * p.x[i];
      node.rmax = std::max(node.rmax, p.radius[i]);
    }
    node.mass = m;
    node.com = mc / m;
    for (auto k = node.begin; k < node.end; ++k) {
      const auto i = order_[k];
      const Vec3 e = p.x[i] - node.com;
      add_quadrupole(node.q, p.mass[i], e);
      node.bmax = std::max(node.bmax, e.norm());
    }
  } else {
    double m = 0;
    Vec3 mc = Vec3::Zero();
    for (auto c : node.child)
      if (c >= 0) {
        m += nodes_[c].mass;
        mc += nodes_[c].mass * nodes_[c].com;
        node.rmax = std::max(node.rmax, nodes_[c].rmax);
      }
    node.mass = m;
    node.com = mc / m;
    for (auto c : node.child)
      if (c >= 0) {
        const Node &ch = nodes_[c];
        const Vec3 e = ch.com - node.com;
        for (int k = 0; k < 6; ++k)
          node.q[k] += ch.q[k];
        add_quadrupole(node.q, ch.mass, e);
        node.bmax = std::max(node.bmax, e.norm() + ch.bmax);
      }
  }
  node.open = 2 * half / theta + (node.com - centre).norm();
  return index;
}

Vec3 GravityTree::acceleration_at(const Particles &p, const Vec3 &x, double r_probe,
                                  long long exclude) const {
  Vec3 a = Vec3::Zero();
  if (nodes_.empty())
    return a;
  const bool quad = settings_.multipole_order >= 2;
  std::int32_t stack[512];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node &node = nodes_[stack[--top]];
    const Vec3 d = x - node.com; // from the cell toward the target
    const double r2 = d.squaredNorm();
    const double sep = std::sqrt(r2) - node.bmax;
    if (node.open * node.open < r2 && sep > r_probe + node.rmax) {
      const double r = std::sqrt(r2);
      const double inv_r2 = 1.0 / r2;
      const double inv_r3 = inv_r2 / r;
      a -= node.mass * inv_r3 * d;
      if (quad) {
        const auto &q = node.q;
        const Vec3 qd(q[0] * d[0] + q[3] * d[1] + q[4] * d[2],
                      q[3] * d[0] + q[1] * d[1] + q[5] * d[2],
                      q[4] * d[0] + q[5] * d[1] + q[2] * d[2]);
        const double inv_r5 = inv_r3 * inv_r2;
        a += inv_r5 * qd - 2.5 * d.dot(qd) * inv_r5 * inv_r2 * d;
      }
      continue;
    }
    if (node.leaf) {
      for (auto k = node.begin; k < node.end; ++k) {
        const auto j = order_[k];
        if (static_cast<long long>(j) == exclude)
          continue;
        const Vec3 dj = p.x[j] - x;
        a += (p.mass[j] * softened_factor(dj.squaredNorm(), r_probe + p.radius[j])) * dj;
      }
      continue;
    }
    for (int c = 7; c >= 0; --c)
      if (node.child[c] >= 0)
        stack[top++] = node.child[c];
  }
  return settings_.G * a;
}

void GravityTree::accelerations(const Particles &p, std::vector<Vec3> &acc) const {
  if (settings_.group_size > 0)
    accelerations_grouped(p, acc);
  else
    accelerations_per_particle(p, acc);
}

void GravityTree::accelerations_per_particle(const Particles &p, std::vector<Vec3> &acc) const {
  acc.assign(p.size(), Vec3::Zero());
  const long long n = static_cast<long long>(order_.size());
  // Walk in tree order: neighbouring targets share most of their walk (cache friendly).
#pragma omp parallel for schedule(dynamic, 32) if (n > 512)
  for (long long k = 0; k < n; ++k) {
    const auto i = order_[k];
    acc[i] = acceleration_at(p, p.x[i], p.radius[i], i);
  }
}

} // namespace roche::dem
