#pragma once
// The highlight of picked features (a face and its dual point, a vertex and its dual face, an
// edge and its dual edge), drawn in one way wherever it is drawn: by buildRealScene and
// buildDualScene for Overlay::highlight_*, and by buildHighlightScenes as small scenes drawn on
// top of scenes built without it (the viewer's hover and selection, no rebuild). Model frame;
// dual positions as the dual view shows them (compressDual).
#include <vector>

#include "core/dual_model.h"
#include "render/model_scene.h"

namespace dg::render {

// The radius in pixels of a dual point in a model with `face_count` faces (smaller when many).
float dualPointRadius(int face_count);

// One piece each: the real view's edge e and vertex v; the dual view's ring around a dual point
// `shown` of face f drawn with `radius`, the dual edge a–b of edge e, and the dual face `poly`
// of vertex v (fill and outline). Ids as the features' own (render/ids.h).
// The real view's pieces also go into the scene's x-ray lists, thin, so a highlighted feature
// behind nearer geometry is outlined through it: the edge, the vertex, and a face's boundary
// loops (addHighlightFaceOutline; its fill is a colour change of the base scene).
void addHighlightEdge(Scene& real, const DualModel& m, int e);
void addHighlightFaceOutline(Scene& real, const DualModel& m, int f);
void addHighlightVertex(Scene& real, const DualModel& m, int v);
void addHighlightDualPoint(Scene& dual, const Vec3& shown, float radius, int f);
void addHighlightDualEdge(Scene& dual, const Vec3& a, const Vec3& b, int e);
void addHighlightDualFace(Scene& dual, const std::vector<Vec3>& poly, int v);

// What buildRealScene / buildDualScene draw for highlighting `faces`, `vertices` and `edges`
// beyond the scenes built from `base` alone: the real view's edges and vertices (a highlighted
// face's fill is a colour change of the base scene, palette::kHighlightFace); the dual view's
// rings around dual points, dual edges and dual faces with their outlines. A feature that fails
// in `base` keeps its failure drawing (the failure wins, as in the builders). Indices out of
// range are skipped. `any` when something is highlighted.
struct HighlightScenes {
  Scene real, dual;
  bool any = false;
};
HighlightScenes buildHighlightScenes(const DualModel& m, const Overlay& base, const std::vector<int>& faces,
                                     const std::vector<int>& vertices, const std::vector<int>& edges,
                                     const DualSceneOptions& dual_options);

}  // namespace dg::render
