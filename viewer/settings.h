#pragma once
// The viewer's settings: the display toggles (the `toggle NAME` names), what persists between
// runs (a key=value file), and the multisampling chosen for the GL renderer.
#include <optional>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/model_scene.h"
#include "render/palette.h"

namespace dg::viewer {

// Everything the renderer can draw that the user can switch (the `toggle NAME` names).
struct DisplayToggles {
  bool hull = false, polar = true, dual_faces = true, dual_edges = true, labels = true;
  bool gripper = true, legend = true, compress = true, table = true, axes = true;
  bool face_colors = false;
  bool gripper_models = false;  // G_o and G_i over the gripper (the dual-model lesson, §4.1)
  bool see_through = false;     // grasp points and axis drawn through nearer geometry
  bool frame_time = true;       // the ms/frame readout in the menu bar (never in screenshots)
  bool legend_margin = false;   // each view's legend in a strip beside its geometry, never over it
  // The 2-D mode (render/plane_scene.h): a polygon file's model drawn as the polygon and its dual
  // in the plane, seen along its normal. Not a toggle name and not persisted: opening a polygon
  // file (core/polygon.h) sets it, opening any other clears it, `mode 2d|3d` switches.
  bool plane = false;
  bool operator==(const DisplayToggles&) const = default;
};
// The toggle called `name` (see toggleNames), nullptr when there is none.
bool* findToggle(DisplayToggles& t, const std::string& name);
const std::vector<std::string>& toggleNames();
// The renderer's scene options for the toggles.
render::RealSceneOptions realSceneOptions(const DisplayToggles& t);
render::DualSceneOptions dualSceneOptions(const DisplayToggles& t);

// What persists between runs (a key=value file, see settingsPath).
struct ViewerSettings {
  int width = 1600, height = 940;  // window size, screen coordinates
  float split = 0.5f;              // fraction of the view area given to the real view
  float panel_width = 400;         // sidebar width at scale 1
  DisplayToggles display;
  std::vector<std::string> recent;  // most recent first, at most kMaxRecent
  std::string gripper;              // preset name or file; empty: defaults scaled to the object
  std::string unit = "mm";
  int rolls = 36, points_per_pair = 16;
  double pad_fraction = 0.1;
  // Multisampling of the views: 0 picks it from the GL renderer (msaaFor), else 1, 2, 4 or 8.
  int msaa = 0;
  // How a left drag turns the views: turntable (world up stays up) or arcball (free, with roll).
  render::RotationMode rotation_mode = render::RotationMode::turntable;
  // The size of the panels' type, buttons and labels: 1 to 3 (× the monitor's content scale).
  float ui_scale = 1;
  // The scenes' colours (render/palette.h): the standard palette or its high-contrast variant.
  render::palette::Scheme palette = render::palette::Scheme::standard;
  static constexpr int kMaxRecent = 10;
};

// The settings file: $DUALGRASP_CONFIG_DIR/settings.ini when that is set (tests redirect it),
// else $XDG_CONFIG_HOME/dualgrasp/settings.ini, else ~/.config/dualgrasp/settings.ini; empty
// when none of those variables is set.
std::string settingsPath();
// Reads settings; a missing file gives the defaults, unknown keys and bad values are skipped.
// A ui_scale outside 1 to 3 is refused: one line for it in `refused` (when given), the default kept.
ViewerSettings loadSettings(const std::string& path, std::vector<std::string>* refused = nullptr);
std::string formatSettings(const ViewerSettings& s);
ViewerSettings parseSettings(const std::string& text, std::vector<std::string>* refused = nullptr);
// "standard" / "high-contrast"; parsePalette gives nullopt for any other text.
const char* paletteName(render::palette::Scheme s);
std::optional<render::palette::Scheme> parsePalette(const std::string& text);
// The whole text as a finite number within lo..hi, else nullopt: the one number rule of the
// settings file and of --ui-scale (a bad value leaves the default).
std::optional<double> numberIn(const std::string& text, double lo, double hi);
// The UI scale from text: a number from kMinUiScale to kMaxUiScale, else nullopt.
inline constexpr float kMinUiScale = 1, kMaxUiScale = 3;
std::optional<float> parseUiScale(const std::string& text);
// Writes the file (creating its directory); throws dg::Error naming the path on failure.
void saveSettings(const std::string& path, const ViewerSettings& s);
// Moves `path` to the front of the recent list (absolute path, no duplicates, capped).
void addRecent(ViewerSettings& s, const std::string& path);
// "turntable" / "arcball"; parseRotationMode gives nullopt for any other text.
const char* rotationModeName(render::RotationMode m);
std::optional<render::RotationMode> parseRotationMode(const std::string& text);

// The multisample count for the views: `setting` when non-zero, else 1 on a software
// rasterizer (the GL_RENDERER string names llvmpipe, softpipe or a software renderer: there 4×
// MSAA multiplies the fill cost), 4 elsewhere.
int msaaFor(int setting, const std::string& gl_renderer);
bool softwareRenderer(const std::string& gl_renderer);

}  // namespace dg::viewer
