#pragma once
// What an animation shows: a list of snapshot states, one a frame (app/snapshot_job.h), which
// `animate` renders through one context (app/snapshot_batch.h). Each source below turns one
// state into such a list; anything else that can say what each frame shows (a lesson's steps)
// can feed the same renderer with its own list.
#include <optional>
#include <utility>
#include <vector>

#include "app/snapshot_job.h"
#include "core/planner.h"

namespace dg::app {

using FrameStates = std::vector<SnapshotState>;

// The gripper's roll about the grasp axis (§4.1) from `from_deg` to `to_deg`, both ends shown,
// `frames` evenly spaced (≥ 2; one frame shows `from_deg`). `base` must name a pair.
FrameStates rollSweepFrames(const SnapshotState& base, double from_deg, double to_deg, int frames);

// The dualization origin (§3.2) moving on the segment from → to (file frame), both ends shown:
// each frame is its own model, dualized from its point.
FrameStates originPathFrames(const SnapshotState& base, const Vec3& from, const Vec3& to, int frames);

// The camera turning by `degrees` of azimuth about the origin from base's: frame k at
// k·degrees/frames, so a full turn (360) loops without a repeated frame.
FrameStates orbitFrames(const SnapshotState& base, double degrees, int frames);

// The shortest arc of rolls (degrees, from ≤ to, to − from < 360) that holds every valid roll
// of `point` of `pair` in the plan: where the valid rolls wrap past 0, `from` is negative.
// Unset when none of the point's rolls is valid.
std::optional<std::pair<double, double>> validRollArc(const PlanResult& plan, int pair, int point);

}  // namespace dg::app
