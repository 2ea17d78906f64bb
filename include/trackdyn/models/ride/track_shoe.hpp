#pragma once
// One rigid track shoe (pitch L, width b) on soft soil (Li & Tang 2015, sec. 2.4; docs/ride.md):
// the pressure under it is taken as linear, found from the resultant normal force N and its moment M
// about the shoe centre (eccentricity e = M / N, + toward the front pin):
//   |e| <  L/6           trapezoid   p = N/(b L) (1 +/- 6 e / L)
//   |e| == L/6           triangle    p_max = 2 N / (b L), zero at the other pin
//   L/6 < |e| < L/2      partial contact over c = 3 (L/2 - |e|) from the loaded pin, p_max = 2 N / (b c)
// and the shear force under it follows from Janosi-Hanamoto with the shoe's shear displacement.
#include "trackdyn/terrain/soil.hpp"

namespace trackdyn::soft {

enum class ShoeContact { None, Trapezoid, Triangle, Partial };
const char* to_string(ShoeContact c);

// Linear pressure over [xi_start, xi_end] (local coordinate from the rear pin, 0..L): p(xi) linear from
// p_start to p_end, zero outside.
struct ShoePressure {
  ShoeContact contact = ShoeContact::None;
  double xi_start = 0.0, xi_end = 0.0;
  double p_start = 0.0, p_end = 0.0;
  double at(double xi) const {
    if (contact == ShoeContact::None || xi < xi_start || xi > xi_end || xi_end <= xi_start) return 0.0;
    return p_start + (p_end - p_start) * (xi - xi_start) / (xi_end - xi_start);
  }
  double max() const { return p_start > p_end ? p_start : p_end; }
};

// N >= 0 (N <= 0: no contact), M about the shoe centre (N m, + when the load lies toward the front pin).
ShoePressure linear_shoe_pressure(double normal_N, double moment_Nm, double pitch_m, double width_m);

// Shear force (N, + forward on the track) under a shoe: b * integral (c + p tan phi)(1 - exp(-|j|/K)) dxi
// over the contact, sign of j. The shear displacement of the soil at xi is j = slip * d(xi), d = the
// distance behind the point where shearing starts (Wong: j = i x from the front of the contact),
// d(xi) = max(0, d_front + L - xi) with d_front that distance for the front pin; |j| <= j_limit (the slip
// displacement accumulated since the start). Negative slip (braking) gives a negative force.
double shoe_shear_force(const ShoePressure& p, const SoilLaw& soil, double pitch_m, double width_m,
                        double d_front_m, double slip, double j_limit_m = 1e300);

}  // namespace trackdyn::soft
