#include "trackdyn/terrain/road_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>

namespace trackdyn::soft {

double iso8608_gd_n0(std::string_view letter, const std::string& field) {
  if (letter.size() == 1) {
    char c = letter[0];
    if (c >= 'a' && c <= 'h') c = static_cast<char>(c - 'a' + 'A');
    if (c >= 'A' && c <= 'H') return 16e-6 * std::pow(4.0, c - 'A');
  }
  throw ConfigError({}, field, fmt::format("expected an ISO 8608 road class A..H, got '{}'", letter));
}

void RandomRoadParams::check(const schema::Context& ctx) const {
  if (gd_n0_m3 == 0.0) (void)iso8608_gd_n0(iso_class, ctx.join("iso_class"));
  if (!(n_max_cycles_per_m > n_min_cycles_per_m))
    ctx.fail("n_max_cycles_per_m", fmt::format("expected more than n_min_cycles_per_m = {:g}, got {:g}",
                                                n_min_cycles_per_m, n_max_cycles_per_m));
}

double RandomRoadParams::gd_n0() const { return gd_n0_m3 > 0.0 ? gd_n0_m3 : iso8608_gd_n0(iso_class); }

double RandomRoadParams::psd(double n) const { return gd_n0() * std::pow(n / kIsoReferenceFrequency, -waviness); }

double RandomRoadParams::variance_m2() const {
  const double g = gd_n0(), n0 = kIsoReferenceFrequency, a = n_min_cycles_per_m, b = n_max_cycles_per_m;
  if (std::abs(waviness - 1.0) < 1e-12) return g * n0 * std::log(b / a);
  const double e = 1.0 - waviness;
  return g * std::pow(n0, waviness) * (std::pow(b, e) - std::pow(a, e)) / e;
}

RoadProfile RoadProfile::random(const RandomRoadParams& p) {
  schema::validate(p);
  RoadProfile r;
  r.kind_ = Kind::Random;
  const auto m = static_cast<std::size_t>(p.components);
  const double dn = (p.n_max_cycles_per_m - p.n_min_cycles_per_m) / static_cast<double>(m);
  std::mt19937_64 gen(static_cast<std::uint64_t>(p.seed));
  r.n_.resize(m);
  r.a_.resize(m);
  r.phase_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const double n = p.n_min_cycles_per_m + (static_cast<double>(k) + 0.5) * dn;
    r.n_[k] = n;
    r.a_[k] = std::sqrt(2.0 * p.psd(n) * dn);  // variance a^2/2 = Gd(n) dn
    // Uniform phase in [0, 2 pi) from the top 53 bits (the same on every platform).
    const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
    r.phase_[k] = 2.0 * std::numbers::pi * u;
  }
  return r;
}

RoadProfile RoadProfile::from_points(std::vector<double> x, std::vector<double> z, const std::string& label) {
  if (x.size() != z.size() || x.size() < 2)
    throw ConfigError(label, {}, fmt::format("expected at least 2 points, got {}", std::min(x.size(), z.size())));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(z[i]))
      throw ConfigError(label, fmt::format("point {}", i + 1), "expected finite numbers");
    if (i > 0 && !(x[i] > x[i - 1]))
      throw ConfigError(label, fmt::format("point {}", i + 1),
                        fmt::format("distance_m must be strictly increasing, got {:g} after {:g}", x[i], x[i - 1]));
  }
  RoadProfile r;
  r.kind_ = Kind::Table;
  r.x_ = std::move(x);
  r.z_ = std::move(z);
  return r;
}

double RoadProfile::height(double x) const {
  switch (kind_) {
    case Kind::Flat: return 0.0;
    case Kind::Random: {
      double s = 0.0;
      for (std::size_t k = 0; k < n_.size(); ++k) s += a_[k] * std::cos(2.0 * std::numbers::pi * n_[k] * x + phase_[k]);
      return s;
    }
    case Kind::Table: {
      if (x <= x_.front()) return z_.front();
      if (x >= x_.back()) return z_.back();
      const auto it = std::upper_bound(x_.begin(), x_.end(), x);
      const auto i = static_cast<std::size_t>(it - x_.begin());
      const double w = (x - x_[i - 1]) / (x_[i] - x_[i - 1]);
      return z_[i - 1] + w * (z_[i] - z_[i - 1]);
    }
  }
  return 0.0;
}

double RoadProfile::slope(double x) const {
  switch (kind_) {
    case Kind::Flat: return 0.0;
    case Kind::Random: {
      double s = 0.0;
      for (std::size_t k = 0; k < n_.size(); ++k) {
        const double w = 2.0 * std::numbers::pi * n_[k];
        s -= a_[k] * w * std::sin(w * x + phase_[k]);
      }
      return s;
    }
    case Kind::Table: {
      if (x < x_.front() || x > x_.back()) return 0.0;
      auto it = std::upper_bound(x_.begin(), x_.end(), x);
      if (it == x_.end()) --it;
      const auto i = static_cast<std::size_t>(it - x_.begin());
      return (z_[i] - z_[i - 1]) / (x_[i] - x_[i - 1]);
    }
  }
  return 0.0;
}

std::vector<double> RoadProfile::sample(double x0, double dx, std::size_t count) const {
  std::vector<double> z(count, 0.0);
  if (kind_ == Kind::Table) {
    for (std::size_t j = 0; j < count; ++j) z[j] = height(x0 + dx * static_cast<double>(j));
  } else if (kind_ == Kind::Random) {
    constexpr std::size_t kRefresh = 512;  // exact phasor every kRefresh points (no drift)
    for (std::size_t k = 0; k < n_.size(); ++k) {
      const double w = 2.0 * std::numbers::pi * n_[k];
      const double cd = std::cos(w * dx), sd = std::sin(w * dx), a = a_[k];
      double c = 0, s = 0;
      for (std::size_t j = 0; j < count; ++j) {
        if (j % kRefresh == 0) {
          const double th = w * (x0 + dx * static_cast<double>(j)) + phase_[k];
          c = std::cos(th);
          s = std::sin(th);
        }
        z[j] += a * c;
        const double c2 = c * cd - s * sd;
        s = s * cd + c * sd;
        c = c2;
      }
    }
  }
  return z;
}

}  // namespace trackdyn::soft
