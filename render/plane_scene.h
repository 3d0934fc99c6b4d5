#pragma once
// The 2-D mode's two views of a polygon's model (core/polygon.h: the prism of a .poly file), seen
// orthographically along the polygon plane's normal. Real view: the polygon, each edge a line
// (picked as its side face, render id Face), each vertex a point (picked as its vertical edge,
// id Edge). Dual view (ch. 2, Remarks 2.3.2–2.3.4, D²): each edge's dual point (id DualPoint,
// signed as in 3-D) and each vertex's dual line, drawn as the dual polygon's edge between the
// dual points of its two edges (id DualEdge, the model's dual edge, §3.1.2) and, when the vertex
// is highlighted, as the whole line. The caps and what only they make (their dual points on the
// ±w axis, the dual edges to them, the vertices' dual faces) are left out. Labels, signs, the
// shared dual points ("B,C+") and the radial compression are the 3-D views' (render/model_scene.h).
#include <array>
#include <vector>

#include "core/polygon.h"
#include "render/model_scene.h"

namespace dg::render {

// What buildRealScene / buildDualScene draw when their options say `plane` (model frame).
Scene buildPlaneRealScene(const DualModel& model, const Overlay& overlay, const RealSceneOptions& options);
Scene buildPlaneDualScene(const DualModel& model, const Overlay& overlay, const DualSceneOptions& options);

// The two ends of edge `face` (a side face) in the polygon's plane, model frame.
std::array<Vec3, 2> polygonEdgeEnds(const DualModel& model, const PolygonSection& section, int face);

// The whole dual line of polygon vertex `edge` (a vertical edge): the line through the dual
// points of its two edges, {u : Q·u = 1} for the vertex Q (Remark 2.3.4), as a polyline in the
// dual view's display space (compressDual with r0), long enough to leave a view of `radius`.
std::vector<Vec3> vertexDualLine(const DualModel& model, int edge, double r0, double radius);

// The 2-D highlight of faces (edges of the polygon) and edges (its vertices) into the scenes
// (HighlightScenes' 2-D form): a thick line over the edge and a ring round its dual point; a
// large point at the vertex and its whole dual line.
void addPlaneHighlight(Scene& real, Scene& dual, const DualModel& model, const std::vector<int>& faces,
                       const std::vector<int>& edges, const DualSceneOptions& dual_options);

}  // namespace dg::render
