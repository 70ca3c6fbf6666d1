#pragma once
// Rigid and fluid Roche limits of Agrusa & Michel (2026), Sect. 2.1. Distances in metres.
#include "analytic/satellite_system.h"

namespace roche::analytic {

/// Classic rigid Roche limit, (2 rho1/rho2)^{1/3} R1 (paper Eq. 7, Aggarwal & Oberbeck 1974).
double rigid_roche_limit(const SatelliteSystem &system);

/// Rigid limit of a synchronous sphere, tide plus rotation: (3 rho1/rho2)^{1/3} R1.
double rigid_roche_limit_rotating(const SatelliteSystem &system);

/// Fluid Roche limit, 2.455 (rho1/rho2)^{1/3} R1 (Chandrasekhar 1969, as quoted by the paper).
double fluid_roche_limit(const SatelliteSystem &system);

/// Second-order rigid-body Roche limit d_strip = d_2oRRL, the paper's closed form (Eq. 16):
/// (10 / (alpha beta (16 - 3 alpha^2 - 3 beta^2)))^{1/3} (3 rho1/rho2)^{1/3} R1.
double strip_distance(const SatelliteSystem &system);

/// The same limit without the Taylor expansion: the outermost root in d of
///   -G M2/a^2 - 3G/(2a^4) (B + C - 2A) + G M1/(d-a)^2 - G M1/d^2 + G (M1+M2) a / d^3 = 0
/// (paper Eq. 12, MacCullagh gravity, exact point-mass tide, synchronous rotation), with the
/// ellipsoid's moments A = M2 (b^2+c^2)/5, B = M2 (a^2+c^2)/5, C = M2 (a^2+b^2)/5.
double strip_distance_full(const SatelliteSystem &system);

/// The sub-primary net acceleration whose root strip_distance_full() finds [m s^-2], positive
/// outward (away from the satellite's centre, toward the primary).
double sub_primary_net_acceleration_maccullagh(const SatelliteSystem &system, double d);

} // namespace roche::analytic
