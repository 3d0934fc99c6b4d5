#pragma once
// What one view draws, as plain data the renderer uploads once and the viewer can reuse
// (rebuild only when the model or the overlay changes, not when the camera moves). Positions
// are in the view's own space: the model frame for the real view, dual space (after the
// display compression, see DualSceneOptions) for the dual view.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/dual_space.h"

namespace dg::render {

// RGBA in [0, 1] as written to the 8-bit framebuffer (display values, no sRGB conversion
// anywhere: shading scales these values directly).
using Color = std::array<float, 4>;

struct TriangleVertex {
  float position[3];
  float normal[3];
  float color[4];
  std::uint32_t id;
};

struct LineInstance {  // a segment drawn `width` pixels wide
  float a[3];
  float b[3];
  float color[4];
  float width;
  std::uint32_t id;
};

struct PointInstance {  // a sphere impostor `radius` pixels across half
  float center[3];
  float color[4];
  float radius;
  std::uint32_t id;
};

// A planar polygon drawn over a face (the overlap polygon): any loops, even-odd fill, so it may
// be non-convex, have holes or several pieces. Filled with the stencil buffer, no triangulation.
struct Decal {
  std::vector<std::vector<Vec3>> loops;
  Color color{};
  std::uint32_t id = 0;
  Vec3 normal = Vec3::UnitZ();  // the face's outward normal: seen from behind it is not drawn
};

struct Label {
  Vec3 position = Vec3::Zero();
  std::string text;
  Color color{0.05f, 0.05f, 0.08f, 1.0f};
  // When non-zero the label is drawn only where the ID pass shows this id at the label's
  // pixel (labels of hidden faces stay hidden).
  std::uint32_t anchor = 0;
  // Pixel offset of the text's left edge from the projected position; 0 centres the text.
  float offset_x = 0, offset_y = 0;
  // More ids any one of which also shows the label (the faces that share one dual point).
  std::vector<std::uint32_t> also_anchors{};
  // Labels compete for room in this order (higher first); the ones left over are counted.
  float priority = 0;
};

struct LegendEntry {
  enum class Shape { Dot, Line, Swatch };
  Color color{};
  std::string text;
  Shape shape = Shape::Swatch;
};

struct Scene {
  std::string title;
  std::vector<TriangleVertex> opaque;       // lit, depth-written
  std::vector<TriangleVertex> translucent;  // lit, order-independent (weighted blended OIT)
  std::vector<Decal> decals;                // unlit, over the opaque faces
  std::vector<LineInstance> lines;          // depth-tested
  std::vector<PointInstance> points;        // depth-tested
  std::vector<LineInstance> xray_lines;     // drawn over everything (the grasp axis)
  std::vector<PointInstance> xray_points;   // (grasp points on hidden faces)
  std::vector<Label> labels;
  std::vector<LegendEntry> legend;
  std::vector<std::string> notes;  // lines under the legend
  double radius = 1;               // bounding radius about the origin (camera fitting)
};

// Helpers used by the scene builders (and handy for the viewer's own additions).
void addTriangle(std::vector<TriangleVertex>& out, const Vec3& a, const Vec3& b, const Vec3& c,
                 const Color& color, std::uint32_t id);
void addLine(std::vector<LineInstance>& out, const Vec3& a, const Vec3& b, const Color& color,
             float width, std::uint32_t id);
void addPoint(std::vector<PointInstance>& out, const Vec3& p, const Color& color, float radius,
              std::uint32_t id);
// Adds `offset` to every position of the scene (triangles, decals, lines, points, labels):
// the same drawing in a frame whose origin sits at −offset. Normals and sizes stay.
void translateScene(Scene& scene, const Vec3& offset);
// Convex or star-shaped polygon as a fan around its centroid (translucent dual faces).
void addPolygonFan(std::vector<TriangleVertex>& out, const std::vector<Vec3>& polygon,
                   const Color& color, std::uint32_t id);

}  // namespace dg::render
