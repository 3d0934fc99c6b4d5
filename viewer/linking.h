#pragma once
// Linking the two views: the picked-id ↔ table entry (face ↔ dual point, vertex ↔ dual face,
// edge ↔ dual edge), and the hover and selection drawn without rebuilding the scenes. Model frame.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/dual_model.h"
#include "render/highlight_scene.h"
#include "render/model_scene.h"

namespace dg::viewer {

// The linked features of a picked render id (render/ids.h): a face and its dual point both
// give face; a vertex and its dual face give vertex; an edge and its dual edge give edge.
struct Link {
  int face = -1, vertex = -1, edge = -1;
  bool empty() const { return face < 0 && vertex < 0 && edge < 0; }
  bool operator==(const Link&) const = default;
};
Link linkOf(const DualModel& m, std::uint32_t id);
// The table entry for a link, one or two lines, e.g.
// "face E: dual (-0.29, 0, 0), sign -, distance 3.40, on hull".
std::string describeLink(const DualModel& m, const Link& link);
// Adds the link to the overlay's highlight lists.
void highlight(render::Overlay& ov, const Link& link);

// ---- hover and selection without rebuilding the scenes
// The scenes are built once without the highlight (Overlay::highlight_* empty); a hover or
// selection change then only recolours the highlighted faces in place and redraws a small
// scene per view on top, drawn after the base one in the same viewport.

// The faces of `links` the real view recolours (to palette::kHighlightFace): all but those
// failing in `base` (the failure colour wins, as in buildRealScene). Sorted, no duplicates.
std::vector<int> highlightedFaces(const render::Overlay& base, const std::vector<Link>& links);
// render::buildHighlightScenes for the links' faces, vertices and edges.
render::HighlightScenes highlightScenes(const DualModel& m, const render::Overlay& base, const std::vector<Link>& links,
                                        const render::DualSceneOptions& dual_options);
// Where each face's triangles sit in a real scene's opaque vertices: (face, first vertex, vertex
// count) runs, sorted by face, so one face can be recoloured on the GPU in place.
struct FaceRun {
  int face = -1, first = 0, count = 0;
};
std::vector<FaceRun> faceRuns(const render::Scene& real);
// The runs of face f within `runs` (faceRuns order), as a [begin, end) index range.
std::pair<size_t, size_t> runsOf(const std::vector<FaceRun>& runs, int f);

// A face's name, or "f<K>" when out of range.
std::string faceLabel(const DualModel& m, int f);

}  // namespace dg::viewer
