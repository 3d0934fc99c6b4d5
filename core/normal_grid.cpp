#include "core/normal_grid.h"

#include <utility>

namespace dg {

NormalGrid::NormalGrid(const std::vector<Vec3>& normals, double angle) {
  // Normals within θ of each other differ by less than 2 sin(θ/2) < θ in every coordinate;
  // `reach` adds a margin far above rounding.
  const double a = std::max(std::abs(angle), 1e-9);
  // Cells no narrower than 2^-17, so that an index fits in 21 bits (wider cells only add
  // candidates; callers test the angle themselves).
  cell = std::max(2 * a, std::ldexp(1.0, -17));
  reach = a * (1 + 1e-9) + 1e-15;
  std::vector<std::pair<Key, int>> all(normals.size());
  for (size_t i = 0; i < normals.size(); ++i) all[i] = {cellOf(normals[i]), int(i)};
  std::sort(all.begin(), all.end());
  members.resize(all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    members[i] = all[i].second;
    if (i == 0 || all[i].first != all[i - 1].first) {
      keys.push_back(all[i].first);
      start.push_back(int(i));
    }
  }
  end.assign(start.begin() + (start.empty() ? 0 : 1), start.end());
  end.push_back(int(all.size()));
  size_t cap = 16;
  while (cap < 2 * keys.size()) cap *= 2;
  mask = cap - 1;
  slots.assign(cap, -1);
  for (size_t c = 0; c < keys.size(); ++c) {
    size_t s = hash(keys[c]) & mask;
    while (slots[s] >= 0) s = (s + 1) & mask;
    slots[s] = int(c);
  }
}

}  // namespace dg
