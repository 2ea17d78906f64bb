#pragma once
// The terrain under one track, sampled on a regular grid along x (docs/ride.md, "Terrain memory"):
// the road height h(x) and the largest sinkage z_max(x) reached so far (multi-pass effect).
// Lookups are O(1) (index arithmetic + linear interpolation). z_max is *model memory*: the ride model
// changes it only in sim::Model::after_step(), once per accepted step.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace trackdyn::soft {

class TerrainGrid {
 public:
  TerrainGrid() = default;
  TerrainGrid(double x0, double dx, std::vector<double> heights)
      : x0_(x0), dx_(dx), inv_dx_(1.0 / dx), h_(std::move(heights)), zmax_(h_.size(), 0.0) {}

  double x0() const { return x0_; }
  double spacing() const { return dx_; }
  std::size_t size() const { return h_.size(); }
  double x_at(std::size_t g) const { return x0_ + dx_ * static_cast<double>(g); }

  double height(double x) const { return interp(h_, x); }
  double max_sinkage(double x) const { return interp(zmax_, x); }
  // Both at once (one index computation).
  void lookup(double x, double& h, double& zmax) const {
    const double u = (x - x0_) * inv_dx_;
    std::size_t i = 0;
    double w = 0.0;
    if (u > 0.0) {
      i = static_cast<std::size_t>(u);
      if (i + 1 >= h_.size()) {
        h = h_.back();
        zmax = zmax_.back();
        return;
      }
      w = u - static_cast<double>(i);
    }
    h = h_[i] + w * (h_[i + 1] - h_[i]);
    zmax = zmax_[i] + w * (zmax_[i + 1] - zmax_[i]);
  }
  double height_at(std::size_t g) const { return h_[g]; }
  double max_sinkage_at(std::size_t g) const { return zmax_[g]; }

  // First grid index at or after x (clamped to [0, size]).
  std::size_t first_index_at_or_after(double x) const {
    const double u = std::ceil((x - x0_) * inv_dx_);
    if (!(u > 0.0)) return 0;
    return std::min(h_.size(), static_cast<std::size_t>(u));
  }
  // Raises z_max at grid point g to `sinkage` if larger (memory update: after_step only).
  void record(std::size_t g, double sinkage) {
    if (sinkage > zmax_[g]) zmax_[g] = sinkage;
  }
  const std::vector<double>& max_sinkage_values() const { return zmax_; }
  void set_max_sinkage_values(const std::vector<double>& z) { zmax_ = z; }

 private:
  double interp(const std::vector<double>& v, double x) const {
    const double u = (x - x0_) * inv_dx_;
    if (!(u > 0.0)) return v.front();
    const auto i = static_cast<std::size_t>(u);
    if (i + 1 >= v.size()) return v.back();
    const double w = u - static_cast<double>(i);
    return v[i] + w * (v[i + 1] - v[i]);
  }
  double x0_ = 0.0, dx_ = 1.0, inv_dx_ = 1.0;
  std::vector<double> h_{0.0, 0.0}, zmax_{0.0, 0.0};
};

}  // namespace trackdyn::soft
