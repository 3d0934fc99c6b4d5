#include "app/animation_frames.h"

#include <algorithm>

#include "core/error.h"

namespace dg::app {

namespace {
double along(int k, int frames) { return frames < 2 ? 0.0 : double(k) / double(frames - 1); }
}  // namespace

FrameStates rollSweepFrames(const SnapshotState& base, double from_deg, double to_deg, int frames) {
  if (!base.pair) throw Error("--roll-sweep", "needs --pair (the pair whose gripper rolls)");
  FrameStates out(size_t(std::max(frames, 0)), base);
  for (int k = 0; k < frames; ++k) out[size_t(k)].roll_deg = from_deg + (to_deg - from_deg) * along(k, frames);
  return out;
}

FrameStates originPathFrames(const SnapshotState& base, const Vec3& from, const Vec3& to, int frames) {
  FrameStates out(size_t(std::max(frames, 0)), base);
  for (int k = 0; k < frames; ++k) out[size_t(k)].model.origin_in_file = from + (to - from) * along(k, frames);
  return out;
}

FrameStates orbitFrames(const SnapshotState& base, double degrees, int frames) {
  FrameStates out(size_t(std::max(frames, 0)), base);
  for (int k = 0; k < frames; ++k)
    out[size_t(k)].options.rotation.azimuth_deg = base.options.rotation.azimuth_deg + degrees * k / frames;
  return out;
}

std::optional<std::pair<double, double>> validRollArc(const PlanResult& plan, int pair, int point) {
  std::vector<double> rolls;
  for (const Grasp& g : plan.grasps)
    if (g.pair == pair && g.point == point) rolls.push_back(g.roll_deg);
  if (rolls.empty()) return std::nullopt;
  std::sort(rolls.begin(), rolls.end());
  // The arc leaves out the widest gap between neighbouring valid rolls (around the circle).
  size_t after = 0;  // the arc starts at rolls[after]
  double widest = rolls.front() + 360 - rolls.back();
  for (size_t i = 1; i < rolls.size(); ++i)
    if (rolls[i] - rolls[i - 1] > widest) widest = rolls[i] - rolls[i - 1], after = i;
  if (after == 0) return std::make_pair(rolls.front(), rolls.back());
  return std::make_pair(rolls[after] - 360, rolls[after - 1]);
}

}  // namespace dg::app
