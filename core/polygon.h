#pragma once
// Polygons in the plane, the thesis's two-dimensional case (ch. 2: "the two dimensional cases are
// obtained by simply setting the z and w values to zero"; §5.1, §5.6.2, §6.5–6.8). A polygon is
// modelled as the prism it sweeps along z, centred on z = 0: each edge is a side face whose plane
// contains the z axis direction, so its dual point P' = n/(d − n·o) has w = 0 and is the edge
// line's 2-D dual point (2.3.1, g: ax + by = 1 → (a, b)); each vertex is a vertical edge whose
// dual edge joins the dual points of its two side faces, a segment of the vertex's 2-D dual line
// (Remark 2.3.4). The dual model, its signs, names, labels and the origin move are then the 3-D
// ones (core/dual_model.h, core/dualization_origin.h); the two caps and what only they make
// (their dual points on the ±w axis, the dual edges to them) are not part of the 2-D picture.
//
// The file (extension .poly, docs/VIEWER.md "2-D mode"): '#' starts a comment, one vertex a line
// in order around the polygon, "x y [NAME]", NAME naming the edge from this vertex to the next
// (default A, B, … in order). Any orientation; the polygon must be simple.
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "core/feature_names.h"
#include "core/mesh.h"

namespace dg {

struct Polygon {
  std::string source;
  std::vector<Vec2> vertices;           // in file order (either orientation), file units
  std::vector<std::string> edge_names;  // edge k: vertices[k] → vertices[k+1 mod n]
  InputPrecision precision;             // of the file's numbers
};

// True when `path` names a polygon file (extension .poly, any case).
bool isPolygonFile(const std::string& path);

// Reads and checks a polygon file. Throws dg::Error naming the file and the problem (with the
// line where there is one): a line that is not "x y [NAME]", a non-finite number, fewer than 3
// vertices, two vertices at the same point, a vertex on the straight line of its two edges, a
// polygon that crosses, touches or turns back on itself (not simple), a bad or repeated name.
Polygon readPolygon(const std::string& path);

// The names of the prism's caps (reserved: no edge may use them).
inline const char* kTopCapName = "top";
inline const char* kBottomCapName = "bottom";

// The prism's half height: half of the polygon's bounding-box diagonal, rounded up to a power
// of two (so ±h exactly representable), file units.
double prismHalfHeight(const Polygon& polygon);

// The prism of the polygon as a closed, outward triangle soup in the file frame: z from −h to +h
// (h = prismHalfHeight), two triangles per side face, the caps ear-clipped.
TriangleMesh polygonPrism(const Polygon& polygon);

// The names of the prism's faces for applyFeatureNames: each edge's above its middle halfway up
// its side face, the caps kTopCapName / kBottomCapName.
FeatureNames polygonFeatureNames(const Polygon& polygon);

// The resting facet of a prism's hull (§3.2 in the plane): the side facet whose outward normal
// points most nearly along the file's −y (lowest index on a tie), so a polygon drawn on a
// horizontal bottom edge keeps its file axes as the model's. `hull` in the file's axes. −1 when
// no facet is a side facet.
int polygonRestFacet(const std::vector<HullFacet>& hull);

// The 2-D features of a polygon's model (a prism built from a .poly file), model frame.
struct PolygonSection {
  Vec3 normal = Vec3::UnitZ();  // the polygon plane's normal (the file's +z in the model frame)
  std::vector<int> edges;       // side faces: the polygon's edges (model face ids)
  std::vector<int> vertices;    // vertical edges: the polygon's vertices (model edge ids)
  std::vector<int> caps;        // the two cap faces
  std::vector<char> is_edge;    // per model face: a side face
  std::vector<char> is_vertex;  // per model edge: a vertical edge
  // Vertex k's point in the polygon's plane: the middle of its vertical edge (model frame).
  Vec3 point(const DualModel& model, int model_edge) const;
};

// The section of `model`; empty lists when the model is not a prism of a polygon file.
PolygonSection polygonSection(const DualModel& model);

}  // namespace dg
