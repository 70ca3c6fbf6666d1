#include "dem/broad_search.h"

#include <algorithm>
#include <array>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace roche::dem {

namespace {
constexpr std::int64_t offset = std::int64_t(1) << 20;
constexpr std::int64_t mask = (std::int64_t(1) << 21) - 1;

inline std::uint64_t cell_key(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return (std::uint64_t((ix + offset) & mask) << 42) | (std::uint64_t((iy + offset) & mask) << 21) |
         std::uint64_t((iz + offset) & mask);
}
} // namespace

std::vector<Pair> find_pairs(const std::vector<Vec3> &x, const std::vector<double> &radius,
                             const std::vector<std::uint8_t> &include, double factor,
                             double extra) {
  const std::size_t n = x.size();
  double rmax = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (include[i]) {
      ++count;
      rmax = std::max(rmax, radius[i]);
    }
  if (count < 2)
    return {};
  const double h = 2.0 * factor * rmax + extra; // no pair can span more than one cell
  const double inv_h = 1.0 / h;

  // Particles sorted by cell (z fastest in the key, so the three cells (ix, iy, iz - 1..iz + 1)
  // are adjacent in the sorted order).
  struct Entry {
    std::uint64_t key;
    std::uint32_t index;
    bool operator<(const Entry &o) const {
      return key < o.key || (key == o.key && index < o.index);
    }
  };
  std::vector<Entry> sorted;
  sorted.reserve(count);
  std::vector<std::array<std::int64_t, 3>> cell(n);
  for (std::size_t i = 0; i < n; ++i)
    if (include[i]) {
      for (int c = 0; c < 3; ++c)
        cell[i][c] = static_cast<std::int64_t>(std::floor(x[i][c] * inv_h));
      sorted.push_back(
          {cell_key(cell[i][0], cell[i][1], cell[i][2]), static_cast<std::uint32_t>(i)});
    }
  std::sort(sorted.begin(), sorted.end());
  // Unique cells: key and range of members in `sorted`.
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> start;
  for (std::size_t k = 0; k < sorted.size(); ++k)
    if (k == 0 || sorted[k].key != sorted[k - 1].key) {
      keys.push_back(sorted[k].key);
      start.push_back(static_cast<std::uint32_t>(k));
    }
  start.push_back(static_cast<std::uint32_t>(sorted.size()));
  const long long n_cells = static_cast<long long>(keys.size());

  // For each cell, the ranges of `sorted` covering its 27 neighbours: nine column searches
  // (one per (dx, dy)) instead of 27 searches per particle.
  struct Range {
    std::uint32_t begin, end;
  };
  std::vector<std::array<Range, 9>> near(keys.size());
#pragma omp parallel for schedule(static) if (n_cells > 256)
  for (long long c = 0; c < n_cells; ++c) {
    const auto i0 = sorted[start[c]].index;
    int r = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto lo = cell_key(cell[i0][0] + dx, cell[i0][1] + dy, cell[i0][2] - 1);
        const auto hi = cell_key(cell[i0][0] + dx, cell[i0][1] + dy, cell[i0][2] + 1);
        const auto a = std::lower_bound(keys.begin(), keys.end(), lo) - keys.begin();
        auto b = a;
        while (b < n_cells && keys[b] <= hi)
          ++b;
        near[c][r++] = Range{start[a], start[b]};
      }
  }

  // Partners j > i of each particle, cell by cell; each thread fills its own buffer for a
  // contiguous block of particles (in index order), so concatenating the buffers in thread
  // order gives the list sorted by (i, j) whatever the number of threads.
  std::vector<std::uint32_t> cell_of(n, 0);
  for (long long c = 0; c < n_cells; ++c)
    for (auto k = start[c]; k < start[c + 1]; ++k)
      cell_of[sorted[k].index] = static_cast<std::uint32_t>(c);
  std::vector<std::vector<Pair>> buffers;
#pragma omp parallel if (count > 2048)
  {
#ifdef _OPENMP
    const int threads = omp_get_num_threads(), me = omp_get_thread_num();
#else
    const int threads = 1, me = 0;
#endif
#pragma omp single
    buffers.resize(threads);
    auto &out = buffers[me];
    std::vector<std::uint32_t> partners;
    const long long nn = static_cast<long long>(n);
#pragma omp for schedule(static)
    for (long long ii = 0; ii < nn; ++ii) {
      if (!include[ii])
        continue;
      const auto i = static_cast<std::uint32_t>(ii);
      partners.clear();
      for (const auto &r : near[cell_of[i]])
        for (auto k = r.begin; k < r.end; ++k) {
          const std::uint32_t j = sorted[k].index;
          if (j <= i)
            continue;
          const double cut = factor * (radius[i] + radius[j]) + extra;
          if ((x[j] - x[i]).squaredNorm() < cut * cut)
            partners.push_back(j);
        }
      std::sort(partners.begin(), partners.end());
      for (auto j : partners)
        out.emplace_back(i, j);
    }
  }
  std::vector<Pair> pairs;
  std::size_t total = 0;
  for (const auto &b : buffers)
    total += b.size();
  pairs.reserve(total);
  for (const auto &b : buffers)
    pairs.insert(pairs.end(), b.begin(), b.end());
  return pairs;
}

} // namespace roche::dem
