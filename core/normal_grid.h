#pragma once
// Unit normals hashed on a grid, for finding the normals within an angle of a query without
// comparing all pairs: used for coplanar merging (core/dual_model_steps.cpp, core/hull.cpp) and
// for the parallel candidates of criterion 1 (core/suitable_pairs.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/dual_space.h"

namespace dg {

// Unit normals bucketed on a grid of cells two angles wide (at least 2^-17), with exact cell
// keys: the normals within `angle` of a query lie in at most two cells per axis, and near()
// visits those cells.
// Cell c holds the indices members[start[c] .. end[c]) in increasing order; callers may
// shrink a cell by compacting its members and lowering end[c].
struct NormalGrid {
  using Key = uint64_t;  // the three cell indices, 21 bits each (cells are at least 2^-17 wide)
  NormalGrid(const std::vector<Vec3>& normals, double angle);  // angle in radians
  // Calls visit(c) for each non-empty cell that can hold a normal within the angle of n.
  template <class F>
  void near(const Vec3& n, F&& visit) const {
    int64_t lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = index(n[k] - reach);
      hi[k] = index(n[k] + reach);
    }
    for (int64_t x = lo[0]; x <= hi[0]; ++x)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t z = lo[2]; z <= hi[2]; ++z)
          if (const int c = find(pack(x, y, z)); c >= 0) visit(c);
  }
  std::vector<int> start, end, members;

private:
  static constexpr int64_t kBias = int64_t(1) << 20;
  static Key pack(int64_t x, int64_t y, int64_t z) {
    return uint64_t(x + kBias) << 42 | uint64_t(y + kBias) << 21 | uint64_t(z + kBias);
  }
  static uint64_t hash(Key k) {
    k *= 0x9E3779B97F4A7C15ull;
    return k ^ (k >> 31);
  }
  // Cell index of one coordinate; unit normals (and the reach around them) stay far inside the
  // 21 bits, anything else is clamped to the outermost cells.
  int64_t index(double v) const {
    return int64_t(std::floor(std::clamp(v, -2.0, 2.0) / cell));
  }
  Key cellOf(const Vec3& n) const { return pack(index(n.x()), index(n.y()), index(n.z())); }
  int find(Key k) const {
    for (size_t s = hash(k) & mask; slots[s] >= 0; s = (s + 1) & mask)
      if (keys[size_t(slots[s])] == k) return slots[s];
    return -1;
  }
  double cell = 1, reach = 0;
  std::vector<Key> keys;    // one per cell, sorted
  std::vector<int> slots;   // open addressing: cell key → cell, −1 empty
  size_t mask = 0;
};

}  // namespace dg
