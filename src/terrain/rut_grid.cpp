#include "trackdyn/terrain/rut_grid.hpp"

#include <algorithm>
#include <cmath>

#include "trackdyn/core/error.hpp"

namespace trackdyn::soft {

namespace {
// Node indices beyond this are refused (a vehicle 10^7 grid spacings from the origin): no overflow.
constexpr double kMaxIndex = 1e10;

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
static_assert(RutGrid::kTile == 32, "rut_depth's shifts assume tiles of 32 nodes");
}  // namespace

RutGrid::RutGrid(double spacing_m, std::size_t max_tiles) : h_(spacing_m), inv_h_(1.0 / spacing_m), max_tiles_(max_tiles) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw ConfigError({}, "grid_spacing_m", "expected a terrain grid spacing > 0 m");
  if (max_tiles < 1) throw ConfigError({}, "max_grid_tiles", "expected at least one tile");
}

RutGrid::RutGrid(const RutGrid& o)
    : h_(o.h_), inv_h_(o.inv_h_), max_tiles_(o.max_tiles_), order_(o.order_), forgotten_(o.forgotten_) {
  for (const auto& [k, t] : o.tiles_) tiles_.emplace(k, std::make_unique<Tile>(*t));
}

RutGrid& RutGrid::operator=(const RutGrid& o) {
  if (this != &o) {
    RutGrid copy(o);
    *this = std::move(copy);
  }
  return *this;
}

bool RutGrid::index(double X, double Y, std::int64_t& i, std::int64_t& j) const {
  const double u = std::floor(X * inv_h_ + 0.5), v = std::floor(Y * inv_h_ + 0.5);
  if (!(std::abs(u) < kMaxIndex) || !(std::abs(v) < kMaxIndex)) return false;
  i = static_cast<std::int64_t>(u);
  j = static_cast<std::int64_t>(v);
  return true;
}

const RutGrid::Node* RutGrid::find(double X, double Y) const {
  std::int64_t i = 0, j = 0;
  if (!index(X, Y, i, j)) return nullptr;
  return find_node(i, j);
}

// Rut depth at grid coordinates (u, v) = (X, Y) / h, |u|, |v| < kMaxIndex: bilinear between the four
// nodes around it.
inline double RutGrid::depth_uv(double u, double v) const {
  // floor() by truncation (|u| < 1e10 fits an int64; std::floor is a library call without SSE4.1)
  double fu = static_cast<double>(static_cast<std::int64_t>(u)), fv = static_cast<double>(static_cast<std::int64_t>(v));
  if (fu > u) fu -= 1.0;
  if (fv > v) fv -= 1.0;
  const auto i = static_cast<std::int64_t>(fu), j = static_cast<std::int64_t>(fv);
  const double a = u - fu, b = v - fv;
  const std::int64_t li = i & (kTile - 1), lj = j & (kTile - 1);
  if (li < kTile - 1 && lj < kTile - 1) {  // all four nodes in one tile: at most one tile look-up
    const std::int64_t k = key(i >> 5, j >> 5);
    if (k != cache_key_) {
      const auto it = tiles_.find(k);
      cache_key_ = k;
      cache_tile_ = it == tiles_.end() ? nullptr : it->second.get();
    }
    if (!cache_tile_) return 0.0;
    const Node* n = cache_tile_->nodes + li * kTile + lj;
    const double z00 = static_cast<double>(n[0].rut_m), z01 = static_cast<double>(n[1].rut_m);
    const double z10 = static_cast<double>(n[kTile].rut_m), z11 = static_cast<double>(n[kTile + 1].rut_m);
    return (1.0 - a) * ((1.0 - b) * z00 + b * z01) + a * ((1.0 - b) * z10 + b * z11);
  }
  auto z = [&](std::int64_t p, std::int64_t q) {
    const Node* n = find_node(p, q);
    return n ? static_cast<double>(n->rut_m) : 0.0;
  };
  return (1.0 - a) * ((1.0 - b) * z(i, j) + b * z(i, j + 1)) + a * ((1.0 - b) * z(i + 1, j) + b * z(i + 1, j + 1));
}

double RutGrid::rut_depth(double X, double Y) const {
  if (tiles_.empty()) return 0.0;
  const double u = X * inv_h_, v = Y * inv_h_;
  if (!(std::abs(u) < kMaxIndex - 1.0) || !(std::abs(v) < kMaxIndex - 1.0)) return 0.0;
  return depth_uv(u, v);
}

bool RutGrid::rut_depths_along(double X0, double Y0, double dX, double dY, std::size_t n, double* out) const {
  if (tiles_.empty() || n == 0) return false;
  const double u0 = X0 * inv_h_, v0 = Y0 * inv_h_, du = dX * inv_h_, dv = dY * inv_h_;
  const double last_u = u0 + static_cast<double>(n) * du, last_v = v0 + static_cast<double>(n) * dv;
  const double lim = kMaxIndex - 1.0;  // beyond it (or not finite) no memory is read, as in rut_depth()
  const bool in_range = std::abs(u0) < lim && std::abs(v0) < lim && std::abs(last_u) < lim && std::abs(last_v) < lim;
  bool any = false;
  for (std::size_t p = 0; p < n; ++p) {
    const double t = static_cast<double>(p);
    out[p] = in_range ? depth_uv(u0 + t * du, v0 + t * dv) : rut_depth(X0 + t * dX, Y0 + t * dY);
    any = any || out[p] > 0.0;
  }
  return any;
}

const RutGrid::Node* RutGrid::find_node(std::int64_t i, std::int64_t j) const {
  const std::int64_t ti = floor_div(i, kTile), tj = floor_div(j, kTile);
  const std::int64_t k = key(ti, tj);
  if (k != cache_key_) {  // the last tile asked for (found or missing) is remembered
    const auto it = tiles_.find(k);
    cache_key_ = k;
    cache_tile_ = it == tiles_.end() ? nullptr : it->second.get();
  }
  if (!cache_tile_) return nullptr;
  return &cache_tile_->nodes[(i - ti * kTile) * kTile + (j - tj * kTile)];
}

RutGrid::Node* RutGrid::node(std::int64_t i, std::int64_t j) {
  const std::int64_t ti = floor_div(i, kTile), tj = floor_div(j, kTile);
  const std::int64_t k = key(ti, tj);
  auto it = tiles_.find(k);
  if (it == tiles_.end()) {
    if (tiles_.size() >= max_tiles_) {  // forget the oldest tile
      tiles_.erase(order_.front());
      order_.pop_front();
      ++forgotten_;
    }
    it = tiles_.emplace(k, std::make_unique<Tile>()).first;
    order_.push_back(k);
    cache_key_ = INT64_MIN;  // the map may have rehashed: the cached pointer stays valid, but be safe
    cache_tile_ = nullptr;
  }
  return &it->second->nodes[(i - ti * kTile) * kTile + (j - tj * kTile)];
}

void RutGrid::press_node(double X, double Y, double rut_m, double pressure_Pa) {
  std::int64_t i = 0, j = 0;
  if (!index(X, Y, i, j)) return;
  Node* n = node(i, j);
  n->rut_m = std::max(n->rut_m, static_cast<float>(rut_m));
  n->pressure_Pa = std::max(n->pressure_Pa, static_cast<float>(pressure_Pa));
}

void RutGrid::press(double X, double Y, double cx, double cy, double a, double b, double rut_m, double pressure_Pa,
                    bool nearest_if_none) {
  if (!(rut_m > 0.0) && !(pressure_Pa > 0.0)) return;
  // Bounding box of the rectangle in node indices; test every node of the box against the rectangle.
  const double ex = std::abs(cx) * a + std::abs(cy) * b, ey = std::abs(cy) * a + std::abs(cx) * b;
  std::int64_t i0 = 0, j0 = 0, i1 = 0, j1 = 0;
  if (!index(X - ex, Y - ey, i0, j0) || !index(X + ex, Y + ey, i1, j1)) return;
  if (i1 - i0 > 4096 || j1 - j0 > 4096) return;  // a rectangle of more than 16 M nodes: not a cell
  bool any = false;
  for (std::int64_t i = i0; i <= i1; ++i)
    for (std::int64_t j = j0; j <= j1; ++j) {
      const double dX = static_cast<double>(i) * h_ - X, dY = static_cast<double>(j) * h_ - Y;
      const double along = dX * cx + dY * cy, across = -dX * cy + dY * cx;
      if (std::abs(along) > a || std::abs(across) > b) continue;
      Node* n = node(i, j);
      n->rut_m = std::max(n->rut_m, static_cast<float>(rut_m));
      n->pressure_Pa = std::max(n->pressure_Pa, static_cast<float>(pressure_Pa));
      any = true;
    }
  if (!any && nearest_if_none) press_node(X, Y, rut_m, pressure_Pa);  // a rectangle smaller than the grid: its nearest node
}

std::vector<RutGrid::Sample> RutGrid::samples() const {
  std::vector<Sample> out;
  for (const auto& [k, t] : tiles_) {
    const auto uk = static_cast<std::uint64_t>(k);
    const auto ti = static_cast<std::int64_t>(static_cast<std::int32_t>(static_cast<std::uint32_t>(uk >> 32)));
    const auto tj = static_cast<std::int64_t>(static_cast<std::int32_t>(static_cast<std::uint32_t>(uk & 0xffffffffu)));
    for (int a = 0; a < kTile; ++a)
      for (int b = 0; b < kTile; ++b) {
        const Node& n = t->nodes[a * kTile + b];
        if (n.rut_m > 0.0f || n.pressure_Pa > 0.0f)
          out.push_back({static_cast<double>(ti * kTile + a) * h_, static_cast<double>(tj * kTile + b) * h_, static_cast<double>(n.rut_m),
                         static_cast<double>(n.pressure_Pa)});
      }
  }
  std::sort(out.begin(), out.end(), [](const Sample& p, const Sample& q) { return p.X_m != q.X_m ? p.X_m < q.X_m : p.Y_m < q.Y_m; });
  return out;
}

}  // namespace trackdyn::soft
