#pragma once
// Terrain memory on a two-dimensional grid in the ground frame (docs/soft_soil.md, "Terrain memory"):
// at each node the deepest sinkage (rut depth) and the largest pressure the soil has carried so far, so
// a track that passes its own rut or the other track's, or a second pass, meets compacted soil (Wong's
// repetitive loading). Nodes are allocated lazily in square tiles where tracks have been; the oldest
// tiles are forgotten beyond a tile budget, so memory stays bounded on any distance. Lookups are
// O(1) (the last tile is cached). The grid is *model memory*: models change it only in
// sim::Model::after_step(), once per accepted step.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <unordered_map>
#include <vector>

namespace trackdyn::soft {

class RutGrid {
 public:
  static constexpr int kTile = 32;  // nodes per tile side

  // `spacing_m` > 0 between nodes; at most `max_tiles` tiles (>= 1) are kept.
  explicit RutGrid(double spacing_m = 0.05, std::size_t max_tiles = 4096);
  RutGrid(const RutGrid&);
  RutGrid& operator=(const RutGrid&);
  RutGrid(RutGrid&&) noexcept = default;
  RutGrid& operator=(RutGrid&&) noexcept = default;
  ~RutGrid() = default;

  double spacing_m() const { return h_; }
  // Rut depth (deepest sinkage so far, m, >= 0) at (X, Y), interpolated bilinearly between the four
  // nodes around it (continuous in X, Y, so a moving track sees no jumps); 0 on ground no track pressed.
  double rut_depth(double X, double Y) const;
  // rut_depth() at the n points (X0 + i dX, Y0 + i dY), i = 0 .. n-1, into out[i]; false (out not
  // written) when no point lies on ground a track pressed.
  bool rut_depths_along(double X0, double Y0, double dX, double dY, std::size_t n, double* out) const;
  // Largest pressure (Pa) at the node nearest (X, Y).
  double max_pressure(double X, double Y) const {
    const Node* n = find(X, Y);
    return n ? static_cast<double>(n->pressure_Pa) : 0.0;
  }
  bool empty() const { return tiles_.empty(); }
  // Raises the rut depth and the largest pressure of every node inside the rectangle centred at
  // (X, Y) with half-lengths (a along the direction (cx, cy), b across it) to the given values; a
  // rectangle that holds no node raises its nearest node, unless `nearest_if_none` is false.
  void press(double X, double Y, double cx, double cy, double a, double b, double rut_m, double pressure_Pa,
             bool nearest_if_none = true);
  // Raises the node nearest (X, Y).
  void press_node(double X, double Y, double rut_m, double pressure_Pa);

  std::size_t tiles() const { return tiles_.size(); }
  std::size_t memory_bytes() const { return tiles_.size() * sizeof(Tile); }
  std::size_t forgotten_tiles() const { return forgotten_; }
  // Every pressed node (rut depth > 0): X, Y, rut depth, largest pressure (for maps).
  struct Sample {
    double X_m, Y_m, rut_m, pressure_Pa;
  };
  std::vector<Sample> samples() const;

 private:
  struct Node {
    float rut_m = 0.0f, pressure_Pa = 0.0f;
  };
  struct Tile {
    Node nodes[kTile * kTile];
  };
  static std::int64_t key(std::int64_t i, std::int64_t j) {
    return static_cast<std::int64_t>((static_cast<std::uint64_t>(i) << 32) ^ (static_cast<std::uint64_t>(j) & 0xffffffffu));
  }
  bool index(double X, double Y, std::int64_t& i, std::int64_t& j) const;
  double depth_uv(double u, double v) const;
  const Node* find(double X, double Y) const;
  const Node* find_node(std::int64_t i, std::int64_t j) const;
  Node* node(std::int64_t i, std::int64_t j);  // allocates the tile

  double h_, inv_h_;
  std::size_t max_tiles_;
  std::unordered_map<std::int64_t, std::unique_ptr<Tile>> tiles_;
  std::deque<std::int64_t> order_;  // allocation order (the oldest first)
  std::size_t forgotten_ = 0;
  mutable std::int64_t cache_key_ = INT64_MIN;
  mutable const Tile* cache_tile_ = nullptr;
};

}  // namespace trackdyn::soft
