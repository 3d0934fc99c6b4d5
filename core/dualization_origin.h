#pragma once
// Moving the dualization origin of a built model (§3.2). The origin only decides where the
// dual points lie: each face plane n·x = d keeps its normal and its place on the part, and
// about a new origin o its offset becomes d − n·o, its dual point P' = n/(d − n·o) (§3.1.1) and
// its sign that of d − n·o. Faces, loops, vertex table, edges, the hull's facets and the resting
// face stay as they are, so the move is O(faces + vertices), without rebuilding the model.
#include <optional>
#include <string>

#include "core/dual_model.h"

namespace dg {

// How close the face planes pass to a proposed origin.
struct OriginClearance {
  int face = -1;        // the face whose plane passes nearest (−1: a model without faces)
  double distance = 0;  // its distance from the origin, file units
  double needed = 0;    // the clearance tolerance in force (Tolerances::plane_clearance × diagonal)
  bool clear() const { return distance >= needed; }
};

// The nearest face plane to `origin_in_file` (file frame, file units). O(faces).
OriginClearance originClearance(const DualModel& model, const Vec3& origin_in_file);

// The one line that refuses an origin, in `unit` (empty: "file units"): "the origin lies within
// 0.0001 mm of face B's plane; needs 0.0002 mm" ("lies on face B's plane" at distance 0).
std::string originRefusal(const DualModel& model, const OriginClearance& c, const std::string& unit);

// Re-dualizes `model` in place about `origin_in_file` (file frame); nullopt: the volume centroid,
// moved off the face planes as buildDualModel moves it (then frame.origin_shift > 0; a chosen
// origin sets it 0). The result equals buildDualModel with that origin up to rounding: the model
// frame keeps its rotation and moves with the origin (mesh, vertices and hull polygons shift by
// the move), offsets, dual points and signs of faces and hull facets follow from their planes,
// and table_dual from the resting facet. Throws dg::Error (naming model.source, with
// originRefusal's line) when a face plane passes within the clearance, leaving `model` as it was.
void moveDualizationOrigin(DualModel& model, const std::optional<Vec3>& origin_in_file, const std::string& unit = "");

}  // namespace dg
