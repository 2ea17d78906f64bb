// ISO 8608 random roads and CSV profiles (docs/ride.md, "Road").
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "trackdyn/core/error.hpp"
#include "trackdyn/scenarios/files.hpp"
#include "trackdyn/terrain/road_profile.hpp"

using namespace trackdyn;
using namespace trackdyn::soft;

namespace {
// In-place radix-2 FFT (size a power of two).
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2.0 * std::numbers::pi / static_cast<double>(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const auto u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= wl;
      }
    }
  }
}

// One-sided Welch PSD (Hann, 50 % overlap) of z sampled at dx: G[k] at n_k = k / (seg dx).
std::vector<double> welch(const std::vector<double>& z, double dx, std::size_t seg) {
  std::vector<double> G(seg / 2 + 1, 0.0), w(seg);
  double U = 0.0;
  for (std::size_t i = 0; i < seg; ++i) {
    w[i] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(seg)));
    U += w[i] * w[i];
  }
  int count = 0;
  for (std::size_t s0 = 0; s0 + seg <= z.size(); s0 += seg / 2) {
    std::vector<std::complex<double>> a(seg);
    for (std::size_t i = 0; i < seg; ++i) a[i] = z[s0 + i] * w[i];
    fft(a);
    for (std::size_t k = 0; k < G.size(); ++k) G[k] += std::norm(a[k]) * 2.0 * dx / U;
    ++count;
  }
  for (double& g : G) g /= count;
  return G;
}
}  // namespace

TEST(Road, Iso8608ClassValues) {
  // ISO 8608:2016 geometric-mean Gd(n0) per class, 1e-6 m^3: A 16, B 64, C 256, D 1024, E 4096, ..., H 262144.
  EXPECT_DOUBLE_EQ(iso8608_gd_n0("A"), 16e-6);
  EXPECT_DOUBLE_EQ(iso8608_gd_n0("C"), 256e-6);
  EXPECT_DOUBLE_EQ(iso8608_gd_n0("E"), 4096e-6);
  EXPECT_DOUBLE_EQ(iso8608_gd_n0("h"), 262144e-6);
  for (const char* bad : {"I", "Z", "", "AB", "0"}) {
    try {
      (void)iso8608_gd_n0(bad, "ground.iso8608.iso_class");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "ground.iso8608.iso_class");
      EXPECT_NE(std::string(e.what()).find("A..H"), std::string::npos);
    }
  }
  RandomRoadParams p;
  p.iso_class = "J";
  EXPECT_THROW(schema::validate(p), ConfigError);
}

TEST(Road, PsdOfLongProfileMatchesTarget) {
  RandomRoadParams p;
  p.iso_class = "C";
  p.seed = 7;
  p.components = 1500;
  const auto road = RoadProfile::random(p);
  const double dx = 0.05;
  const std::size_t n = std::size_t{1} << 16, seg = 8192;  // 3.3 km, segments of 410 m
  const auto z = road.sample(0.0, dx, n);
  const auto G = welch(z, dx, seg);
  const double dn = 1.0 / (static_cast<double>(seg) * dx);
  // Bands +/-15 % around each centre: mean estimate vs mean target within 20 %.
  for (double nc : {0.05, 0.1, 0.3, 1.0, 2.0}) {
    double est = 0.0, tgt = 0.0;
    int bins = 0;
    for (std::size_t k = 1; k < G.size(); ++k) {
      const double nk = static_cast<double>(k) * dn;
      if (nk < nc / 1.15 || nk > nc * 1.15) continue;
      est += G[k];
      tgt += p.psd(nk);
      ++bins;
    }
    ASSERT_GT(bins, 3);
    EXPECT_NEAR(est / tgt, 1.0, 0.2) << "band around " << nc << " cycles/m";
  }
}

TEST(Road, RmsMatchesAnalyticIntegral) {
  RandomRoadParams p;
  p.iso_class = "E";
  p.seed = 3;
  const auto road = RoadProfile::random(p);
  // Gd(n0) n0^2 (1/n_min - 1/n_max) for w = 2.
  const double analytic = p.gd_n0() * 0.01 * (1.0 / p.n_min_cycles_per_m - 1.0 / p.n_max_cycles_per_m);
  EXPECT_NEAR(p.variance_m2(), analytic, 1e-12);
  const double period = 1.0 / ((p.n_max_cycles_per_m - p.n_min_cycles_per_m) / p.components);
  const double dx = 0.02;
  const auto z = road.sample(0.0, dx, static_cast<std::size_t>(period / dx));
  double ss = 0.0;
  for (double v : z) ss += v * v;
  EXPECT_NEAR(std::sqrt(ss / static_cast<double>(z.size())), std::sqrt(analytic), 0.02 * std::sqrt(analytic));
}

TEST(Road, SeededDeterministicAndSampleMatchesDirectSum) {
  RandomRoadParams p;
  p.seed = 11;
  const auto a = RoadProfile::random(p), b = RoadProfile::random(p);
  p.seed = 12;
  const auto c = RoadProfile::random(p);
  EXPECT_EQ(a.height(123.4), b.height(123.4));
  EXPECT_NE(a.height(123.4), c.height(123.4));
  const auto z = a.sample(-5.0, 0.1, 5000);
  for (std::size_t j = 0; j < z.size(); j += 497) EXPECT_NEAR(z[j], a.height(-5.0 + 0.1 * static_cast<double>(j)), 1e-10);
  // slope = derivative of height
  const double h = 1e-6;
  EXPECT_NEAR(a.slope(7.3), (a.height(7.3 + h) - a.height(7.3 - h)) / (2 * h), 1e-6);
}

TEST(Road, CsvProfile) {
  const auto r = read_road_csv(std::string(TRACKDYN_TEST_DATA_DIR) + "/road_ok.csv");
  EXPECT_DOUBLE_EQ(r.height(1.5), 0.02);
  EXPECT_DOUBLE_EQ(r.slope(1.5), 0.02);
  EXPECT_DOUBLE_EQ(r.height(-1.0), 0.0);
  try {
    (void)read_road_csv(std::string(TRACKDYN_TEST_DATA_DIR) + "/road_not_monotonic.csv");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "line 4");
    EXPECT_NE(e.problem().find("strictly increasing"), std::string::npos);
    EXPECT_NE(e.file().find("road_not_monotonic.csv"), std::string::npos);
  }
  EXPECT_THROW((void)read_road_csv("/nonexistent/road.csv"), ConfigError);
}
