#pragma once
// Physical constants and reference values, SI units. Each carries its source.
#include <cmath>

namespace roche::constants {

/// Newtonian constant of gravitation [m^3 kg^-1 s^-2], CODATA 2018.
inline constexpr double G = 6.67430e-11;

inline constexpr double pi = 3.14159265358979323846;

/// Mars GM [m^3 s^-2], Konopliv et al. (2016).
inline constexpr double mars_GM = 4.282837e13;
/// Mars mean (volumetric) radius [m], Seidelmann et al. (2007).
inline constexpr double mars_mean_radius = 3389.5e3;

/// Phobos bulk density [kg m^-3] and DEEVE semiaxes [m], Ernst et al. (2023), as used by
/// Agrusa & Michel (2026), Sect. 2.1.
inline constexpr double phobos_density = 1861.0;
inline constexpr double phobos_deeve_a = 12.95e3;
inline constexpr double phobos_deeve_b = 11.30e3;
inline constexpr double phobos_deeve_c = 9.16e3;
/// Phobos present semimajor axis [m] (Jacobson 2010).
inline constexpr double phobos_semimajor_axis = 9376e3;

inline constexpr double km = 1e3;
inline constexpr double kPa = 1e3;
inline constexpr double deg = pi / 180.0;

} // namespace roche::constants
