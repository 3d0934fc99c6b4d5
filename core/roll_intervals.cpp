#include "core/roll_intervals.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace dg {

bool RollInterval::contains(double deg) const {
  if (full) return true;
  double d = std::fmod(deg, 360.0);
  if (d < 0) d += 360.0;
  // The interval may run past 360: test d and d + 360.
  return (d >= start_deg && d <= end_deg) || (d + 360.0 >= start_deg && d + 360.0 <= end_deg);
}

const RollInterval* intervalContaining(const std::vector<RollInterval>& intervals, double deg) {
  for (const RollInterval& r : intervals)
    if (r.contains(deg)) return &r;
  return nullptr;
}

std::vector<RollInterval> rollIntervals(const PoseChecker& checker, const DualModel& model, int fi, int fj,
                                        const Vec3& point, const std::vector<bool>& valid,
                                        const RollIntervalOptions& options) {
  const int n = int(valid.size());
  std::vector<RollInterval> out;
  if (n == 0) return out;
  if (!(options.resolution_deg > 0)) throw Error("roll interval resolution must be positive");
  const double step = 360.0 / n;
  auto ok = [&](double deg) {
    return checker.checkPose(graspPoseFor(model, fi, fj, point, deg * std::numbers::pi / 180.0), fi, fj).valid;
  };
  // Bisection between a valid roll `in` and an invalid roll `out_deg` (either order on the
  // circle); returns the valid side of the final bracket.
  auto refine = [&](double in, double out_deg) {
    while (std::abs(out_deg - in) > options.resolution_deg) {
      const double mid = 0.5 * (in + out_deg);
      (ok(mid) ? in : out_deg) = mid;
    }
    return in;
  };
  const int first_invalid = int(std::find(valid.begin(), valid.end(), false) - valid.begin());
  if (first_invalid == n) {
    RollInterval all;
    all.start_deg = 0;
    all.end_deg = 360;
    all.full = true;
    out.push_back(all);
    return out;
  }
  // Walk the circle once, starting at an invalid sample, so every run of valid samples is whole.
  for (int s = 1; s <= n; ++s) {
    const int k = (first_invalid + s) % n;
    const int prev = (k + n - 1) % n;
    if (!valid[size_t(k)] || valid[size_t(prev)]) continue;  // k starts a run of valid samples
    int len = 0;
    while (valid[size_t((k + len) % n)]) ++len;
    // Sample angles unwrapped so that the run is increasing: prev < k … k + len − 1 < after.
    const double a_prev = (first_invalid + s - 1) * step, a_first = a_prev + step;
    const double a_last = a_first + (len - 1) * step, a_after = a_last + step;
    RollInterval r;
    r.start_deg = refine(a_first, a_prev);
    r.end_deg = refine(a_last, a_after);
    const double shift = 360.0 * std::floor(r.start_deg / 360.0);
    r.start_deg -= shift;
    r.end_deg -= shift;
    out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const RollInterval& a, const RollInterval& b) { return a.start_deg < b.start_deg; });
  return out;
}

std::vector<RollInterval> rollIntervals(const PoseChecker& checker, const DualModel& model, int fi, int fj,
                                        const Vec3& point, int samples, const RollIntervalOptions& options) {
  if (samples < 1) throw Error("roll intervals need at least one sample");
  std::vector<bool> valid(static_cast<size_t>(samples));
  for (int k = 0; k < samples; ++k)
    valid[size_t(k)] =
        checker.checkPose(graspPoseFor(model, fi, fj, point, (360.0 * k / samples) * std::numbers::pi / 180.0), fi, fj).valid;
  return rollIntervals(checker, model, fi, fj, point, valid, options);
}

}  // namespace dg
