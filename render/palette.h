#pragma once
// The colours of every scene (both views, the figures, the viewer's highlight and legends):
// one place, so a legend entry and what it names always agree. Values as render/scene.h's
// Color (display values in [0, 1]).
#include "render/scene.h"

namespace dg::render::palette {

inline constexpr Color kFace{0.74f, 0.79f, 0.86f, 1};
inline constexpr Color kEdge{0.13f, 0.15f, 0.20f, 1};
inline constexpr Color kConcave{0.92f, 0.36f, 0.04f, 1};
inline constexpr Color kVertex{0.20f, 0.21f, 0.26f, 1};
inline constexpr Color kTable{0.55f, 0.50f, 0.42f, 0.22f};
inline constexpr Color kGrid{0.70f, 0.67f, 0.60f, 1};
inline constexpr Color kAxis[3] = {{0.85f, 0.15f, 0.15f, 1}, {0.10f, 0.58f, 0.20f, 1}, {0.15f, 0.30f, 0.90f, 1}};
inline constexpr Color kHull{0.35f, 0.60f, 0.95f, 0.16f};
inline constexpr Color kHullEdge{0.35f, 0.55f, 0.85f, 1};
inline constexpr Color kPair{0.98f, 0.78f, 0.22f, 1};
inline constexpr Color kPairDark{0.80f, 0.55f, 0.0f, 1};
inline constexpr Color kOverlap{0.05f, 0.68f, 0.45f, 0.80f};
inline constexpr Color kGrasp{0.85f, 0.08f, 0.60f, 1};
// The gripper (§4.1): the outside model G_o, the inside model G_i, the pads, the palm.
inline constexpr Color kGo{0.45f, 0.47f, 0.55f, 0.17f};
inline constexpr Color kGi{1.00f, 0.82f, 0.15f, 0.22f};
// Pads dark, so that red on the gripper only ever means a failing part.
inline constexpr Color kPad{0.16f, 0.17f, 0.21f, 1};
inline constexpr Color kPadEdge{0.05f, 0.05f, 0.08f, 1};
inline constexpr Color kBody{0.42f, 0.45f, 0.53f, 0.30f};
inline constexpr Color kBodyEdge{0.24f, 0.26f, 0.32f, 1};
inline constexpr Color kGoEdge{0.35f, 0.37f, 0.45f, 1};
inline constexpr Color kGiEdge{0.75f, 0.58f, 0.05f, 1};
inline constexpr Color kPalm{0.55f, 0.20f, 0.75f, 1};
inline constexpr Color kPlane{0.55f, 0.20f, 0.75f, 0.18f};
// What fails a criterion (a vertex, an edge, a face, a gripper part) and a failing face's fill.
inline constexpr Color kFail{0.95f, 0.03f, 0.03f, 1};
inline constexpr Color kFailFace{1.0f, 0.45f, 0.42f, 1};
// Dual space (§3.2): the sign of a face's dual point, dual edges and faces, the polar body.
inline constexpr Color kPlus{0.12f, 0.38f, 0.92f, 1};
inline constexpr Color kMinus{0.96f, 0.45f, 0.08f, 1};
inline constexpr Color kDualEdge{0.28f, 0.30f, 0.36f, 1};
inline constexpr Color kDualFace{0.55f, 0.62f, 0.80f, 0.14f};
inline constexpr Color kPolar{0.25f, 0.72f, 0.42f, 0.20f};
inline constexpr Color kPolarEdge{0.15f, 0.55f, 0.30f, 1};
inline constexpr Color kTableDual{0.55f, 0.38f, 0.20f, 1};
// Features the user picked or hovers (--highlight, the viewer's selection), and a highlighted
// face's fill in the real view.
inline constexpr Color kHighlight{0.00f, 0.72f, 0.85f, 1};
inline constexpr Color kHighlightFace{0.55f, 0.90f, 0.96f, 1};
// One pastel per face (toggle face-colors), face f gets kFacePalette[f mod its size]: hues 30°
// or more apart, in an order where neighbours differ, none near the teal highlight (hues 165°–210°
// left out), the pair yellow or the failing red, so a highlighted, paired or failing face never
// looks like an ordinary coloured one.
inline constexpr Color kFacePalette[] = {
    {0.95f, 0.75f, 0.55f, 1},  // hue 30
    {0.55f, 0.95f, 0.75f, 1},  // hue 150
    {0.75f, 0.55f, 0.95f, 1},  // hue 270
    {0.75f, 0.95f, 0.55f, 1},  // hue 90
    {0.55f, 0.65f, 0.95f, 1},  // hue 225
    {0.95f, 0.55f, 0.75f, 1},  // hue 330
    {0.55f, 0.95f, 0.55f, 1},  // hue 120
    {0.65f, 0.55f, 0.95f, 1},  // hue 255
    {0.95f, 0.85f, 0.55f, 1},  // hue 45
    {0.95f, 0.55f, 0.95f, 1},  // hue 300
};
inline constexpr Color kText{0.05f, 0.05f, 0.10f, 1};
inline constexpr Color kInk{0.05f, 0.05f, 0.10f, 1};
inline constexpr Color kBackground{0.975f, 0.975f, 0.965f, 1};

// ---- The high-contrast variant (presenter mode, a washed-out projector at the back of a room).
// Every colour above has its high-contrast counterpart: a white background; edges, vertices and
// text black; the dual signs, the pair, the highlight and the failing red darker and fully
// saturated; translucent surfaces (hull, polar, dual faces, table, gripper models) about twice as
// opaque. What a colour means is the same in both schemes, so a legend stays right.
enum class Scheme { standard, high_contrast };
inline constexpr Color kBackgroundHighContrast{1, 1, 1, 1};
struct SchemeEntry {
  Color standard, high_contrast;
};
inline constexpr SchemeEntry kHighContrast[] = {
    {kFace, {0.80f, 0.85f, 0.93f, 1}},         {kEdge, {0, 0, 0, 1}},
    {kConcave, {0.85f, 0.25f, 0.0f, 1}},       {kVertex, {0, 0, 0, 1}},
    {kTable, {0.45f, 0.40f, 0.32f, 0.40f}},    {kGrid, {0.45f, 0.42f, 0.36f, 1}},
    {kAxis[0], {0.80f, 0.0f, 0.0f, 1}},        {kAxis[1], {0.0f, 0.50f, 0.0f, 1}},
    {kAxis[2], {0.0f, 0.15f, 0.85f, 1}},       {kHull, {0.20f, 0.45f, 0.95f, 0.30f}},
    {kHullEdge, {0.05f, 0.30f, 0.80f, 1}},     {kPair, {1.0f, 0.75f, 0.0f, 1}},
    {kPairDark, {0.65f, 0.40f, 0.0f, 1}},      {kOverlap, {0.0f, 0.60f, 0.35f, 0.90f}},
    {kGrasp, {0.80f, 0.0f, 0.55f, 1}},         {kGo, {0.30f, 0.32f, 0.40f, 0.30f}},
    {kGi, {1.0f, 0.75f, 0.0f, 0.40f}},         {kPad, {0.05f, 0.05f, 0.08f, 1}},
    {kPadEdge, {0, 0, 0, 1}},                  {kBody, {0.30f, 0.33f, 0.42f, 0.45f}},
    {kBodyEdge, {0.10f, 0.11f, 0.15f, 1}},     {kGoEdge, {0.15f, 0.16f, 0.22f, 1}},
    {kGiEdge, {0.60f, 0.42f, 0.0f, 1}},        {kPalm, {0.45f, 0.05f, 0.70f, 1}},
    {kPlane, {0.45f, 0.05f, 0.70f, 0.30f}},    {kFail, {0.90f, 0.0f, 0.0f, 1}},
    {kFailFace, {1.0f, 0.35f, 0.30f, 1}},      {kPlus, {0.0f, 0.25f, 0.90f, 1}},
    {kMinus, {0.90f, 0.35f, 0.0f, 1}},         {kDualEdge, {0.05f, 0.05f, 0.10f, 1}},
    {kDualFace, {0.40f, 0.48f, 0.75f, 0.28f}}, {kPolar, {0.10f, 0.62f, 0.30f, 0.35f}},
    {kPolarEdge, {0.0f, 0.42f, 0.15f, 1}},     {kTableDual, {0.45f, 0.25f, 0.05f, 1}},
    {kHighlight, {0.0f, 0.55f, 0.75f, 1}},     {kHighlightFace, {0.45f, 0.85f, 0.95f, 1}},
    {kText, {0, 0, 0, 1}},                     {kBackground, kBackgroundHighContrast},
};

// `c` in `scheme`: its entry of kHighContrast; a colour not listed there (a face's pastel, a
// scene's own colour) keeps its hue, its lines darkened by a quarter and its translucency
// halved, so nothing faint survives the high-contrast scheme.
Color inScheme(const Color& c, Scheme scheme);
// Every colour of `scene` (triangles, lines, points, decals, labels, legend) in `scheme`.
void applyScheme(Scene& scene, Scheme scheme);

}  // namespace dg::render::palette
