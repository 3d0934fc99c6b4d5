#pragma once
// Figures made of several panels (a real view, a dual view, a 2-D picture, a caption strip),
// each rendered as its own frame at its own text size and copied into one image. Used by
// `dualgrasp figures`; the pieces (planar camera, caption scene, screen shift) suit any
// composite picture. Pixels: image coordinates, origin top left.
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace dg::render {

struct FigurePanel {
  Scene scene;
  Camera camera;
  Viewport rect;          // where the panel goes in the figure (pixels)
  float text_scale = 2;   // text size: 10·text_scale pixels (render/font.h)
};

struct FigureOptions {
  int width = 1600, height = 900;
  int samples = 4;
  Color background{0.975f, 0.975f, 0.965f, 1.0f};
  Color divider{0.55f, 0.55f, 0.58f, 1.0f};  // 2-pixel lines along inner panel borders
};

// A panel with no geometry: `title` in the larger font and `lines` under it (the caption strip
// naming the thesis figure).
Scene captionScene(const std::string& title, const std::vector<std::string>& lines);
// Height in pixels a caption scene needs at `text_scale` for that many lines under the title.
int captionHeight(int lines, float text_scale);

// Renders every panel into its rect (each its own frame: its camera sees the whole panel) on a
// background-filled image of options.width × options.height, with dividers where panels meet.
// Panels must lie inside the image; throws dg::Error otherwise.
Image renderFigure(Renderer& renderer, const std::vector<FigurePanel>& panels,
                   const FigureOptions& options);

// A camera looking along −z at the plane z = 0 (x right, y up) that shows the box lo..hi whole
// in a viewport of `aspect` (width/height), centred. Scene units.
Camera planarCamera(const Vec2& lo, const Vec2& hi, double aspect);

}  // namespace dg::render
