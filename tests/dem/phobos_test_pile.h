#pragma once
// The small Phobos piles of the DEM tests: the paper's DEEVE (12.95 x 11.30 x 9.16 km,
// 1861 kg/m^3) carved into a cohesionless pile of about `count` particles, and Mars.
#include "dem/rubble_pile.h"

#include <cstdint>
#include <functional>
#include <string>
#include <utility>

namespace roche::dem::test_piles {

constexpr double mars_radius = 3389.5e3; ///< Mars mean radius [m]
constexpr double mars_GM = 4.282837e13;  ///< [m^3 s^-2]

inline RubblePile phobos_deeve_pile(unsigned count, std::uint64_t seed,
                                    std::function<void(const std::string &)> log = {}) {
  RubblePileSettings s;
  s.particle_count = count;
  s.bulk_density = 1861;
  s.seed = seed;
  s.log = std::move(log);
  return build_rubble_pile(PileShape::ellipsoid(12.95e3, 11.30e3, 9.16e3), s);
}

} // namespace roche::dem::test_piles
