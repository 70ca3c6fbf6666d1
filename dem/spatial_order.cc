#include "dem/spatial_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace roche::dem {

namespace {
/// Interleave the low 21 bits of a, b, c (a highest).
std::uint64_t morton(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  std::uint64_t key = 0;
  for (int bit = 20; bit >= 0; --bit)
    key = (key << 3) | (((a >> bit) & 1) << 2) | (((b >> bit) & 1) << 1) | ((c >> bit) & 1);
  return key;
}
} // namespace

void sort_spatially(Particles &p, double cell) {
  const std::size_t n = p.size();
  if (n < 2 || !(cell > 0))
    return;
  Vec3 lo = p.x[0];
  for (const auto &x : p.x)
    lo = lo.cwiseMin(x);
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = static_cast<std::uint64_t>(std::floor((p.x[i][d] - lo[d]) / cell));
    key[i] = morton(c[0], c[1], c[2]);
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  const auto permute = [&](auto &v) {
    auto copy = v;
    for (std::size_t k = 0; k < n; ++k)
      v[k] = copy[order[k]];
  };
  permute(p.x);
  permute(p.v);
  permute(p.w);
  permute(p.radius);
  permute(p.mass);
  permute(p.inertia);
  permute(p.alive);
}

} // namespace roche::dem
