#pragma once
// The pieces the figures (render/figures.h) are made of: panel sizes, cameras, the caption
// strip, legend trimming and short verdicts. Used by render/figure_*.cpp only. Image pixels,
// origin top left; model frame, file units.
#include <array>
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "core/validity.h"
#include "render/camera.h"
#include "render/figure_layout.h"
#include "render/figures.h"
#include "render/model_scene.h"
#include "render/palette.h"
#include "render/plan_overlay.h"

namespace dg::render::figures {

using namespace palette;
using Inputs = FigureInputs;
using Loaded = FigureInputs::Loaded;

inline constexpr int kWidth = 1600, kHeight = 900;
inline constexpr float kTextScale = 2;  // text scale of every panel (captions use it too)

Color alpha(Color c, float a);

struct View {
  Rotation rotation{35, 22};
  double zoom = 1;
  double shift_x = 0, shift_y = 0;  // fractions of the half-size (see shiftCamera)
};

Viewport area(int x, int y, int w, int h);
FigurePanel panel(Scene scene, const Viewport& rect, const View& v);
FigurePanel planarPanel(Scene scene, const Viewport& rect, const Vec2& lo, const Vec2& hi);
// A caption strip across the top; throws dg::Error when a line does not fit the width.
FigurePanel caption(const std::string& title, const std::vector<std::string>& lines);
// Caption on top, two panels side by side under it.
std::array<Viewport, 2> halves(const FigurePanel& cap);
Image compose(Inputs& in, std::vector<FigurePanel> panels);
// Display position of a dual-space point in the dual scene built with `o`.
Vec3 shown(const DualModel& m, const DualSceneOptions& o, const Vec3& p);
// Removes the legend entries whose text starts with `prefix`.
void dropLegendEntry(Scene& s, const std::string& prefix);
// The entries every real view has (faces, edges, origin): left out where the legend is long.
void dropGenericEntries(Scene& s);
std::string fmt(const char* f, double a);
std::string words(const char* id);
// The verdict in at most two short lines (tile captions).
std::vector<std::string> shortVerdict(const DualModel& m, const PoseVerdict& v);
// planOverlay at `choice` with the verdict core's `checker` gives at its pose.
PlanOverlay checkedPlanOverlay(const DualModel& m, const PlanResult& p, const PoseChecker& checker,
                               const PlanOverlayChoice& choice);
// Outline of face f as x-ray lines (seen through the object).
void outlineFace(Scene& s, const DualModel& m, int f, const Color& c, float width);
// Dual points can nearly coincide (H' and E' of Fig. 1): a label to the right of a point that
// lies within `fraction` × the scene radius of an earlier labelled point moves to its left.
void separateLabels(Scene& s, double fraction = 0.035);

// The figures (render/figure_model.cpp, figure_checks.cpp, figure_faces.cpp).
Image figObjectAndDual(Inputs& in);
Image figParallelFaces(Inputs& in);
Image figConcaveDual(Inputs& in);
Image figHull(Inputs& in);
Image figPalm(Inputs& in);
Image figTable(Inputs& in);
Image figRollSweep(Inputs& in);
Image figJordan(Inputs& in);
Image figOverlap(Inputs& in);

}  // namespace dg::render::figures
