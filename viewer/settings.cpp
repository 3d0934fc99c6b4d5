#include "viewer/settings.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/output_file.h"
#include "core/planner_limits.h"

namespace dg::viewer {

namespace {

struct ToggleEntry {
  const char* name;
  bool DisplayToggles::*member;
};
const ToggleEntry kToggles[] = {
    {"hull", &DisplayToggles::hull},           {"polar", &DisplayToggles::polar},
    {"dual-faces", &DisplayToggles::dual_faces}, {"dual-edges", &DisplayToggles::dual_edges},
    {"labels", &DisplayToggles::labels},       {"gripper", &DisplayToggles::gripper},
    {"legend", &DisplayToggles::legend},       {"compress", &DisplayToggles::compress},
    {"table", &DisplayToggles::table},         {"axes", &DisplayToggles::axes},
    {"face-colors", &DisplayToggles::face_colors}, {"gripper-models", &DisplayToggles::gripper_models},
    {"frame-time", &DisplayToggles::frame_time},   {"see-through", &DisplayToggles::see_through},
    {"legend-margin", &DisplayToggles::legend_margin},
};


}  // namespace

std::optional<double> numberIn(const std::string& text, double lo, double hi) {
  try {
    size_t used = 0;
    const double x = std::stod(text, &used);
    if (used == text.size() && std::isfinite(x) && x >= lo && x <= hi) return x;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

bool* findToggle(DisplayToggles& t, const std::string& name) {
  for (const ToggleEntry& e : kToggles)
    if (name == e.name) return &(t.*e.member);
  return nullptr;
}

const std::vector<std::string>& toggleNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ToggleEntry& e : kToggles) v.push_back(e.name);
    return v;
  }();
  return names;
}

// ---- settings -------------------------------------------------------------------------------

std::string settingsPath() {
  namespace fs = std::filesystem;
  if (const char* d = std::getenv("DUALGRASP_CONFIG_DIR"); d && *d) return (fs::path(d) / "settings.ini").string();
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x)
    return (fs::path(x) / "dualgrasp" / "settings.ini").string();
  if (const char* h = std::getenv("HOME"); h && *h)
    return (fs::path(h) / ".config" / "dualgrasp" / "settings.ini").string();
  return "";
}

std::string formatSettings(const ViewerSettings& s) {
  std::ostringstream o;
  o << "# dualgrasp view settings\n";
  o << "width=" << s.width << "\nheight=" << s.height << "\nsplit=" << s.split
    << "\npanel_width=" << s.panel_width << "\n";
  DisplayToggles t = s.display;
  for (const std::string& n : toggleNames()) o << "toggle." << n << "=" << (*findToggle(t, n) ? 1 : 0) << "\n";
  o << "gripper=" << s.gripper << "\nunit=" << s.unit << "\nrolls=" << s.rolls
    << "\npoints_per_pair=" << s.points_per_pair << "\npad_fraction=" << s.pad_fraction
    << "\nmsaa=" << (s.msaa == 0 ? std::string("auto") : std::to_string(s.msaa))
    << "\nrotation_mode=" << rotationModeName(s.rotation_mode) << "\nui_scale=" << s.ui_scale
    << "\npalette=" << paletteName(s.palette) << "\n";
  for (const std::string& r : s.recent) o << "recent=" << r << "\n";
  return o.str();
}

ViewerSettings parseSettings(const std::string& text, std::vector<std::string>* refused) {
  ViewerSettings s;
  std::istringstream in(text);
  std::string line;
  // A value outside its range (or no number) leaves the default.
  auto toInt = [](const std::string& v, int lo, int hi, int& out) {
    if (auto x = numberIn(v, lo, hi); x && *x == std::floor(*x)) out = int(*x);
  };
  auto toDouble = [](const std::string& v, double lo, double hi, auto& out) {
    if (auto x = numberIn(v, lo, hi)) out = static_cast<std::decay_t<decltype(out)>>(*x);
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    if (k == "width") toInt(v, 320, 16384, s.width);
    else if (k == "height") toInt(v, 240, 16384, s.height);
    else if (k == "split") toDouble(v, 0.1, 0.9, s.split);
    else if (k == "panel_width") toDouble(v, 200, 1200, s.panel_width);
    else if (k.rfind("toggle.", 0) == 0) {
      if (bool* b = findToggle(s.display, k.substr(7)); b && (v == "0" || v == "1")) *b = v == "1";
    } else if (k == "gripper") s.gripper = v;
    else if (k == "unit" && (v == "mm" || v == "cm" || v == "m" || v == "in")) s.unit = v;
    else if (k == "rolls") toInt(v, 1, kMaxRolls, s.rolls);
    else if (k == "points_per_pair") toInt(v, 1, kMaxPointsPerPair, s.points_per_pair);
    else if (k == "pad_fraction") toDouble(v, 0, 1, s.pad_fraction);
    else if (k == "msaa") {
      if (v == "auto") s.msaa = 0;
      else if (v == "1" || v == "2" || v == "4" || v == "8") s.msaa = std::stoi(v);
    }
    else if (k == "rotation_mode") {
      if (auto m = parseRotationMode(v)) s.rotation_mode = *m;
    }
    else if (k == "ui_scale") {
      if (auto x = parseUiScale(v)) s.ui_scale = *x;
      else if (refused) refused->push_back("ui_scale: expected a number from 1 to 3, got '" + v + "' (using 1)");
    }
    else if (k == "palette") {
      if (auto m = parsePalette(v)) s.palette = *m;
    }
    else if (k == "recent" && !v.empty() && int(s.recent.size()) < ViewerSettings::kMaxRecent) s.recent.push_back(v);
  }
  return s;
}

render::RealSceneOptions realSceneOptions(const DisplayToggles& t) {
  render::RealSceneOptions ro;
  ro.hull = t.hull;
  ro.labels = t.labels;
  ro.table = t.table;
  ro.axes = t.axes;
  ro.face_colors = t.face_colors;
  ro.see_through = t.see_through;
  ro.plane = t.plane;
  return ro;
}

render::DualSceneOptions dualSceneOptions(const DisplayToggles& t) {
  render::DualSceneOptions dop;
  dop.dual_edges = t.dual_edges;
  dop.dual_faces = t.dual_faces;
  dop.polar = t.polar;
  dop.axes = t.axes;
  dop.labels = t.labels;
  dop.table = t.table;
  dop.compress = t.compress;
  dop.plane = t.plane;
  return dop;
}

const char* rotationModeName(render::RotationMode m) {
  return m == render::RotationMode::arcball ? "arcball" : "turntable";
}

std::optional<render::RotationMode> parseRotationMode(const std::string& text) {
  if (text == "turntable") return render::RotationMode::turntable;
  if (text == "arcball") return render::RotationMode::arcball;
  return std::nullopt;
}

ViewerSettings loadSettings(const std::string& path, std::vector<std::string>* refused) {
  if (path.empty()) return {};
  // A missing, odd (FIFO, device) or oversized settings file is no settings file.
  std::string text;
  try {
    text = readRegularFile(path, 1 << 20, "settings file");
  } catch (const Error&) {
    return {};
  }
  std::vector<std::string> why;
  ViewerSettings s = parseSettings(text, &why);
  if (refused)
    for (const std::string& w : why) refused->push_back(path + ": " + w);
  return s;
}

const char* paletteName(render::palette::Scheme s) {
  return s == render::palette::Scheme::high_contrast ? "high-contrast" : "standard";
}

std::optional<render::palette::Scheme> parsePalette(const std::string& text) {
  if (text == "standard") return render::palette::Scheme::standard;
  if (text == "high-contrast") return render::palette::Scheme::high_contrast;
  return std::nullopt;
}

std::optional<float> parseUiScale(const std::string& text) {
  if (auto x = numberIn(text, kMinUiScale, kMaxUiScale)) return float(*x);
  return std::nullopt;
}

void saveSettings(const std::string& path, const ViewerSettings& s) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  writeFilesTogether({OutputFile{path, formatSettings(s), {}}});  // regular files only, whole or not at all
}

void addRecent(ViewerSettings& s, const std::string& path) {
  std::error_code ec;
  std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  if (ec) abs = path;
  std::erase(s.recent, abs);
  s.recent.insert(s.recent.begin(), abs);
  if (int(s.recent.size()) > ViewerSettings::kMaxRecent) s.recent.resize(ViewerSettings::kMaxRecent);
}

// ---- linking --------------------------------------------------------------------------------

bool softwareRenderer(const std::string& r) {
  for (const char* s : {"llvmpipe", "softpipe", "Software Rasterizer", "SWR"})
    if (r.find(s) != std::string::npos) return true;
  return false;
}

int msaaFor(int setting, const std::string& gl_renderer) {
  if (setting > 0) return setting;
  return softwareRenderer(gl_renderer) ? 1 : 4;
}

}  // namespace dg::viewer
