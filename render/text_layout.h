#pragma once
// Where a view's text goes (CPU only, no GL): labels placed so that no two boxes overlap and
// each lies inside the view (nudged to a free spot nearby with a leader line back to its
// anchor, or left out by priority and counted as "+N more"), and the panel with the title,
// legend and notes in the corner where it covers no geometry, its lines wrapped to fit.
// The renderer draws this layout and reports its boxes in Frame::text. Pixels of the view,
// origin at its top left, y down.
#include <cstdint>
#include <string>
#include <vector>

#include "core/dual_space.h"
#include "render/font.h"
#include "render/image.h"
#include "render/scene.h"

namespace dg::render {

struct ViewTransform;

struct TextBox {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool overlaps(const TextBox& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool inside(float width, float height) const { return x0 >= 0 && y0 >= 0 && x1 <= width && y1 <= height; }
};

enum class TextRole { Label, Title, Legend, Note };

enum class LegendMode {
  Corner,  // the first corner (top left, top right, bottom left, bottom right) that covers no geometry
  None,    // no panel: title, legend and notes are left out
  Margin,  // in a strip at the view's right, beside the geometry and never over it: the view's
           // geometry is drawn in what is left of its area (legendStrip)
};

struct OverlayLayoutOptions {
  float text_px = 16;  // pixel size of labels, legend entries and notes; the title is 1.2 ×
  LegendMode legend = LegendMode::Corner;
  float margin = 4;    // free pixels along the view's border
  // Margin: the strip's width (pixels), right of the view's geometry viewport (legendStrip).
  float strip = 0;
};

// The panel's spacing at pixel size px: padding, one legend/note line, the title's line.
struct PanelMetrics {
  float pad = 0, line = 0, title_line = 0, title_px = 0;
};
PanelMetrics panelMetrics(const Font& font, float px);

struct OverlayLayout {
  struct Line {
    TextRole role = TextRole::Note;
    int entry = -1;  // Legend: index into Scene::legend (its swatch sits left of x)
    std::string text;
    float x = 0, y = 0, px = 0;  // top-left corner of the text
    TextBox box;
  };
  struct PlacedLabel {
    int label = -1;     // index into Scene::labels
    float x = 0, y = 0;  // top-left corner of the text
    TextBox box;         // the text with its halo
    Vec2 anchor = Vec2::Zero();  // the projected label position (view pixels)
    bool leader = false;  // moved away from its anchor: a line joins them
  };
  bool has_panel = false;
  TextBox panel;
  int corner = 0;  // 0 top left, 1 top right, 2 bottom left, 3 bottom right
  float swatch = 0;  // side of a legend entry's swatch
  std::vector<Line> lines;
  std::vector<PlacedLabel> labels;
  int hidden = 0;   // visible labels left out for lack of room (the "+N more" note)
  int covered = 0;  // solid geometry under the panel: ID pixels, or projected points without IDs
  float halo = 1;   // halo width around label text (pixels)
};

// The ids that count as geometry a panel must not cover: faces, vertices, dual points, overlap
// polygons, grasp points and the gripper (not axes, edges, the table or translucent dual faces).
bool solidId(std::uint32_t id);
// A face's label stays when the overlap polygon drawn on that face covers its anchor.
bool anchorSeen(std::uint32_t id, std::uint32_t anchor);

// Greedy line breaking at spaces (a word longer than the width is split by characters).
std::vector<std::string> wrapText(const std::string& text, float max_width, float px, const Font& font);

// LegendMode::Margin: the width (pixels) of the strip a view of `area_width` gives its panel:
// the panel's own width (lines wrapped at a third of the area) and the border margins, at most
// 40 % of the area; 0 when the scene has nothing for the panel or another mode is chosen.
float legendStrip(const Scene& scene, const Font& font, const OverlayLayoutOptions& options, float area_width);

// `ids`, when given, is the frame's ID image: labels whose anchors it does not show are
// hidden, and the panel avoids its solid pixels. `view` places the view in that image.
OverlayLayout layoutOverlay(const Scene& scene, const ViewTransform& view, const IdImage* ids,
                            const Font& font, const OverlayLayoutOptions& options);

}  // namespace dg::render
