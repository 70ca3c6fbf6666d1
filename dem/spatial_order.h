#pragma once
// Particles reordered so that neighbours in space are neighbours in memory: along a Morton
// (Z-order) curve through cubic cells. The contact loop reads both particles of every pair and
// the tree walk reads its leaves' members; in the order construction leaves them (largest
// first, at random positions) every partner is a cache miss. Done once per pile (the packing
// hardly rearranges afterwards); measured on the 5500-particle Phobos pile: contact law -7 %,
// list rebuild -28 %.
#include "dem/particles.h"

namespace roche::dem {

/// Reorder all particles (every per-particle array) along the Morton curve of cells of side
/// `cell` [m] (about the largest diameter). Deterministic; ties keep the previous order.
void sort_spatially(Particles &p, double cell);

} // namespace roche::dem
