// Fuzz target: DEM rubble-pile files (dem/pile_io.cc: read_pile, read_matching_pile), the text
// file `roche dem` keeps a settled pile in. The seed is a small pile written by write_pile.
#include "tests/fuzz/fuzz_target.h"

#include "dem/pile_io.h"

#include <fstream>
#include <iterator>

std::vector<std::string> roche::fuzz::builtin_seeds() {
  using namespace roche::dem;
  RubblePile pile;
  pile.minimum_radius = 300;
  pile.particle_density = 3000;
  pile.packing_fraction = 0.6;
  pile.mean_contact_number = 4.5;
  pile.settling_particles = 10;
  pile.scales.normal_stiffness = 1e9;
  pile.scales.time_step = 0.3;
  for (int i = 0; i < 4; ++i) {
    pile.particles.add(Vec3(600.0 * i, 0, -1.0 / 3.0), Vec3(0, 1e-3 * i, 0), 300 + i, 1e11 + i);
    pile.particles.w.back() = Vec3(0, 0, 1e-5 * i);
  }
  pile.particles.alive[2] = 0;
  const auto file = scratch_directory() / "seed-pile.txt";
  write_pile(file, pile, pile_key(RubblePileSettings{}, "ellipsoid volume=1"));
  std::ifstream in(file, std::ios::binary);
  return {std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>())};
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  using namespace roche;
  const auto file = fuzz::scratch_file("pile.txt", data, size);
  dem::RubblePile pile;
  std::string key;
  if (fuzz::accepts("read_pile", [&] { pile = dem::read_pile(file, &key); })) {
    const auto &p = pile.particles;
    const std::size_t n = p.size();
    if (n < 2 || p.x.size() != n || p.v.size() != n || p.w.size() != n || p.radius.size() != n ||
        p.mass.size() != n || p.inertia.size() != n || p.alive.size() != n)
      fuzz::fail("read_pile returned inconsistent particle arrays");
    for (std::size_t i = 0; i < n; ++i)
      if (!(p.radius[i] > 0) || !(p.mass[i] > 0) || !(p.inertia[i] > 0) || p.alive[i] > 1)
        fuzz::fail("read_pile accepted particle " + std::to_string(i) +
                   " with a radius, mass or inertia that is not positive, or a bad alive flag");
  }
  fuzz::accepts("read_matching_pile", [&] { dem::read_matching_pile(file, key); });
  return 0;
}
