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

}  // namespace dg::render::palette
