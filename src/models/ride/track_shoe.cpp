#include "trackdyn/models/ride/track_shoe.hpp"

#include <cmath>

namespace trackdyn::soft {

const char* to_string(ShoeContact c) {
  switch (c) {
    case ShoeContact::None: return "none";
    case ShoeContact::Trapezoid: return "trapezoid";
    case ShoeContact::Triangle: return "triangle";
    case ShoeContact::Partial: return "partial";
  }
  return "?";
}

ShoePressure linear_shoe_pressure(double N, double M, double L, double b) {
  ShoePressure s;
  if (!(N > 0.0)) return s;
  double e = M / N;
  const double emax = 0.5 * L * (1.0 - 1e-9);
  if (e > emax) e = emax;
  if (e < -emax) e = -emax;
  const double sixth = L / 6.0;
  const double rel = 1e-9 * L;
  if (std::abs(e) < sixth - rel) {
    s.contact = ShoeContact::Trapezoid;
    s.xi_start = 0.0;
    s.xi_end = L;
    const double pm = N / (b * L);
    s.p_start = pm * (1.0 - 6.0 * e / L);  // rear pin
    s.p_end = pm * (1.0 + 6.0 * e / L);    // front pin
    return s;
  }
  const double c = std::abs(e) <= sixth + rel ? L : 3.0 * (0.5 * L - std::abs(e));
  s.contact = c >= L ? ShoeContact::Triangle : ShoeContact::Partial;
  const double pmax = 2.0 * N / (b * c);
  if (e > 0) {  // loaded toward the front pin
    s.xi_start = L - c;
    s.xi_end = L;
    s.p_start = 0.0;
    s.p_end = pmax;
  } else {
    s.xi_start = 0.0;
    s.xi_end = c;
    s.p_start = pmax;
    s.p_end = 0.0;
  }
  return s;
}

double shoe_shear_force(const ShoePressure& p, const SoilLaw& soil, double L, double b, double d_front,
                        double slip, double j_limit) {
  if (p.contact == ShoeContact::None) return 0.0;
  // 2-point Gauss-Legendre over the contact interval (integrand smooth: linear x exponential).
  static constexpr double kX[2] = {-0.5773502691896258, 0.5773502691896258};
  static constexpr double kW[2] = {1.0, 1.0};
  const double mid = 0.5 * (p.xi_start + p.xi_end), half = 0.5 * (p.xi_end - p.xi_start);
  double s = 0.0;
  for (int q = 0; q < 2; ++q) {
    const double xi = mid + half * kX[q];
    const double d = d_front + L - xi;
    double j = d > 0.0 ? slip * d : 0.0;
    if (j > j_limit) j = j_limit;
    if (j < -j_limit) j = -j_limit;
    const double tau = soil.shear_stress(p.at(xi), std::abs(j));
    s += kW[q] * (j < 0.0 ? -tau : tau);
  }
  return b * half * s;
}

}  // namespace trackdyn::soft
