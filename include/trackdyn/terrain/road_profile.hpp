#pragma once
// Road elevation profiles for the soft-terrain ride model (docs/ride.md):
//  * ISO 8608:2016 random roads, classes A-H: displacement PSD Gd(n) = Gd(n0) (n/n0)^-w, n0 = 0.1 cycles/m,
//    waviness w = 2, synthesised as a sum of sinusoids with seeded uniform random phases;
//  * measured profiles from a CSV file (distance_m,height_m, distance strictly increasing);
//  * a flat road.
// Heights in m (up positive), distance x in m along the direction of travel.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/core/schema.hpp"

namespace trackdyn::soft {

inline constexpr double kIsoReferenceFrequency = 0.1;  // n0, cycles/m

// Gd(n0) in m^3 of ISO 8608 class `letter` (A..H): the geometric mean of the class band,
// 16e-6 * 4^k for class k = 0 (A) .. 7 (H). Throws ConfigError(field) for any other letter.
double iso8608_gd_n0(std::string_view letter, const std::string& field = "road.iso8608.iso_class");

struct RandomRoadParams {
  std::string iso_class = "E";
  double gd_n0_m3 = 0.0;  // 0: the class value
  double waviness = 2.0;
  double n_min_cycles_per_m = 0.011;
  double n_max_cycles_per_m = 2.83;
  int components = 1200;
  int seed = 1;

  template <class V>
  void visit(V& v) {
    v.field("iso_class", iso_class, {.doc = "ISO 8608 road class A..H (Gd(n0) = 16e-6 * 4^k m^3, k = 0 for A)"});
    v.field("gd_n0_m3", gd_n0_m3,
            {.unit = "m^3", .doc = "displacement PSD at n0 = 0.1 cycles/m; 0 = the class value", .min = 0.0, .max = 1.0});
    v.field("waviness", waviness, {.doc = "PSD exponent w in Gd(n) = Gd(n0) (n/n0)^-w (ISO 8608: 2)", .min = 0.5, .max = 4.0});
    v.field("n_min_cycles_per_m", n_min_cycles_per_m,
            {.unit = "cycles/m", .doc = "lowest spatial frequency synthesised", .min = 0.0, .min_open = true});
    v.field("n_max_cycles_per_m", n_max_cycles_per_m,
            {.unit = "cycles/m", .doc = "highest spatial frequency synthesised", .min = 0.0, .max = 100.0, .min_open = true});
    v.field("components", components,
            {.doc = "number of sinusoids (equal spacing dn; the profile repeats after 1/dn metres)", .min = 1, .max = 100000});
    v.field("seed", seed, {.doc = "random seed of the phases (std::mt19937_64)", .min = 0.0, .max = 2147483647.0});
  }
  void check(const schema::Context& ctx) const;
  // Gd(n0) actually used (explicit value or the class value).
  double gd_n0() const;
  // Target one-sided displacement PSD Gd(n), m^3.
  double psd(double n_cycles_per_m) const;
  // Variance of the band-limited target: integral of Gd over [n_min, n_max], m^2.
  double variance_m2() const;
};

class RoadProfile {
 public:
  RoadProfile() = default;  // flat
  static RoadProfile flat() { return {}; }
  static RoadProfile random(const RandomRoadParams& p);
  static RoadProfile from_points(std::vector<double> x_m, std::vector<double> z_m, const std::string& label = "road");

  // Height and slope dz/dx at x (outside a CSV's range: its end heights).
  double height(double x) const;
  double slope(double x) const;
  // Heights at x0 + j dx, j = 0..count-1 (fast for random roads: phasor recurrence).
  std::vector<double> sample(double x0, double dx, std::size_t count) const;

  enum class Kind { Flat, Random, Table };
  Kind kind() const { return kind_; }
  const std::vector<double>& frequencies() const { return n_; }
  const std::vector<double>& amplitudes() const { return a_; }

 private:
  Kind kind_ = Kind::Flat;
  std::vector<double> n_, a_, phase_;  // random: cycles/m, m, rad
  std::vector<double> x_, z_;          // table
};

}  // namespace trackdyn::soft
