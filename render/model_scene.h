#pragma once
// The two views of a dg::DualModel as Scenes: the real view (object, table, axes, hull) and the
// dual view (signed dual points, dual edges, dual faces, polar of the hull, u/v/w axes), both with
// the planner's Overlay drawn on top (the current pair, its overlap polygon, grasp points and
// axis, the gripper and the features that make the pose fail). Model frame throughout.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "render/scene.h"

namespace dg::render {

// A gripper part as a box given by its 8 corners (model frame). Corner i sits on the +x side
// when i&1, +y when i&2, +z when i&4 of the box's own axes (the gripper frame of §4.1).
struct GripperBox {
  // The gripper's palm, a finger, a finger pad (what it is), and its two models G_o, G_i (§4.1).
  enum class Part { Outside, Inside, Pad, Palm, Finger };
  Part part = Part::Outside;
  std::array<Vec3, 8> corners{};
};

// The overlap polygon of a pair drawn on one face: loops (outer and holes, any orientation,
// even-odd fill) in the model frame; points are projected onto the face's plane.
struct OverlapPolygon {
  int face = -1;
  std::vector<std::vector<Vec3>> loops;
};

// What the planner shows on top of the model; everything is optional.
struct Overlay {
  std::optional<std::array<int, 2>> pair;  // the current pair's face ids
  std::vector<OverlapPolygon> overlap;     // usually one per face of the pair
  std::vector<Vec3> grasp_points;          // OPP_ij (§7.2)
  int current_point = -1;                  // index into grasp_points
  std::optional<std::array<Vec3, 2>> grasp_axis;  // the two pad contact points
  std::vector<GripperBox> gripper;
  // Features that make the current pose fail (DESIGN.md, Validity): drawn red in both views.
  std::vector<int> fail_vertices, fail_edges, fail_faces, fail_gripper;
  // Features picked by the user (--highlight, the viewer's selection): drawn cyan in both views.
  std::vector<int> highlight_faces, highlight_vertices, highlight_edges;
  std::string caption;  // one line under the legend, e.g. the pose's verdict
};

struct RealSceneOptions {
  // The 2-D mode (render/plane_scene.h): a polygon's model drawn as the polygon in its plane.
  bool plane = false;
  bool faces = true, edges = true, vertices = true;
  bool hull = false;  // translucent convex hull
  bool table = true, axes = true, labels = true;
  bool face_colors = false;  // a distinct pastel per face instead of one colour
  bool see_through = false;  // grasp points and axis drawn over nearer geometry (else depth-tested)
  int max_labels = 80;       // labels on at most this many faces, the largest (0: none)
  int max_vertex_points = 20000;
  // Edges: a model with at most `all_edges_up_to` edges draws every model edge (the boundary
  // loops of its merged faces); a denser one draws only feature edges, whose two faces meet at
  // least `feature_angle_deg` apart, so tessellated curves of CAD parts do not hide the part
  // under lines. Concave feature edges are marked either way.
  int all_edges_up_to = 3000;
  double feature_angle_deg = 20;
};

struct DualSceneOptions {
  // The 2-D mode (render/plane_scene.h): the polygon's dual in the plane w = 0.
  bool plane = false;
  bool dual_edges = true, dual_faces = true;
  bool polar = true;  // the polar of the hull: the cell around the dual origin (§5.6)
  bool axes = true, labels = true, table = true;
  // Radial display compression (on by default): |p| beyond r0 is drawn at r0(1 + ln(|p|/r0)),
  // same direction. r0 = 0 picks 2 × the median |P'|.
  bool compress = true;
  double compress_radius = 0;
  int max_labels = 80;  // labels on at most this many dual points, of the largest faces (0: none)
  // Dual faces overlap heavily (each spans its vertex's faces' dual points): beyond this many
  // vertices they hide everything and cost fill rate, so they are left out (noted in the view).
  int max_dual_faces = 2000;
  // Dual edges (and the polar's edges) follow the real view's rule: all of them up to this many
  // edges, beyond it only those of feature edges (faces at least feature_angle_deg apart).
  int all_edges_up_to = 3000;
  double feature_angle_deg = 20;
};

// Whether edge e of `model` is drawn under the rule above: every edge when the model has at most
// `all_edges_up_to`, otherwise only those whose faces' normals differ by ≥ feature_angle_deg.
bool drawEdge(const DualModel& model, int edge, int all_edges_up_to, double feature_angle_deg);

// Where face f's label and its ID-pass test point go: the area centroid of its triangles when
// that lies on the face, otherwise the centroid of its largest triangle. Model frame.
Vec3 faceAnchor(const DualModel& model, int face);

// The `count` faces of largest area (all when count ≥ the face count), in id order.
std::vector<int> largestFaces(const DualModel& model, int count);
// Faces grouped by equal dual points (coplanar faces share one, Fig. 1's B and C): each group in
// id order, groups in order of their first face. Equal: within 1e-9 of the points' length.
std::vector<std::vector<int>> sharedDualPoints(const DualModel& model);
// The label of one dual point shared by `faces`: "B,C+", or "B+,E-" when the signs differ
// (names in alphabetical order).
std::string dualPointLabel(const DualModel& model, const std::vector<int>& faces);

// The compression radius r0 the dual view uses for these options (the median rule when 0).
double dualCompressRadius(const DualModel& model, const DualSceneOptions& options);
// The display position of dual-space point p under radial compression with radius r0 (r0 ≤ 0:
// identity). Keeps the direction; monotone in |p|.
Vec3 compressDual(const Vec3& p, double r0);
// The dual view's note lines on that compression: r0 and the rule when r0 > 0, else "no radial
// compression (true scale)". `lines_bend` adds that dual lines bend beyond r0 (the 2-D view
// draws a vertex's dual line whole).
std::vector<std::string> compressionNotes(double r0, bool lines_bend = false);

// The polar of the convex hull (§5.6, Def 5.6.1): its vertices are the hull facets' dual points,
// one face per hull vertex (dual points of the facets around it, in cyclic order). Hull
// vertices are keyed by HullFacet::polygon_ids; throws dg::Error when a facet lacks them.
std::vector<std::vector<int>> polarFaces(const DualModel& model);

Scene buildRealScene(const DualModel& model, const Overlay& overlay = {},
                     const RealSceneOptions& options = {});
Scene buildDualScene(const DualModel& model, const Overlay& overlay = {},
                     const DualSceneOptions& options = {});
// The same scene written into `scene`, whatever it held: equal to buildDualScene's result (the
// same function writes both), reusing the vectors' storage. The origin drag builds the dual view
// this way at every step, into a scene the window has let go of.
void buildDualScene(Scene& scene, const DualModel& model, const Overlay& overlay = {},
                    const DualSceneOptions& options = {});

}  // namespace dg::render
