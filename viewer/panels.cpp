// The viewer's ImGui panels (no docking in 1.86: one fixed sidebar on the left, the views to the
// right), the menu bar, the help overlay and the view captions and tooltips.
#include <imgui.h>
#include <imgui_stdlib.h>
#include <numbers>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "viewer/viewer.h"
#include "viewer/glossary.h"
#include "viewer/numbers.h"
#include "core/error.h"
#include "core/feature_names.h"
#include "core/polygon.h"
#include "core/planner_limits.h"

namespace dg::viewer {

namespace fs = std::filesystem;

namespace {

// A table row's first cell: the feature's name, selecting the feature on a click and lighting it
// while hovered (the face, edge and vertex tables, 3-D and 2-D).
void featureCell(const std::string& name, const Link& link, int id, Link& selected, Link& hover) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::PushID(id);
  if (ImGui::Selectable(name.c_str(), selected == link, ImGuiSelectableFlags_SpanAllColumns)) selected = link;
  if (ImGui::IsItemHovered()) hover = link;
  ImGui::PopID();
}

const ImVec4 kGood(0.10f, 0.55f, 0.20f, 1), kBad(0.80f, 0.12f, 0.10f, 1), kDim(0.45f, 0.45f, 0.50f, 1);

ImU32 reasonColor(Reason r) {
  switch (r) {
    case Reason::none: return IM_COL32(40, 160, 70, 255);
    case Reason::pad_off_face: return IM_COL32(230, 150, 30, 255);
    case Reason::palm: return IM_COL32(200, 40, 40, 255);
    case Reason::finger: return IM_COL32(150, 40, 160, 255);
    case Reason::table: return IM_COL32(60, 90, 200, 255);
    default: return IM_COL32(120, 120, 120, 255);
  }
}

// Tab completion of a typed path: the longest common prefix of the directory's matching entries.
int completePath(ImGuiInputTextCallbackData* data) {
  if (data->EventFlag != ImGuiInputTextFlags_CallbackCompletion) return 0;
  const std::string typed(data->Buf, size_t(data->BufTextLen));
  fs::path p(typed);
  fs::path dir = typed.empty() || typed.back() == '/' ? fs::path(typed) : p.parent_path();
  const std::string stem = typed.empty() || typed.back() == '/' ? "" : p.filename().string();
  std::error_code ec;
  std::vector<std::string> hits;
  for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir, ec)) {
    std::string name = e.path().filename().string();
    if (name.rfind(stem, 0) == 0) hits.push_back(name + (e.is_directory(ec) ? "/" : ""));
  }
  if (hits.empty()) return 0;
  std::string common = hits[0];
  for (const std::string& h : hits) {
    size_t k = 0;
    while (k < common.size() && k < h.size() && common[k] == h[k]) ++k;
    common.resize(k);
  }
  const std::string full = (dir.empty() ? std::string() : (dir / "").string()) + common;
  if (full.size() > typed.size()) {
    data->DeleteChars(0, data->BufTextLen);
    data->InsertChars(0, full.c_str());
  }
  return 0;
}

// The rows of a sortable table in the order its header's sort asks for (ImGui's sort specs of
// the table being drawn): `key(row, column)` is the value sorted on. Sorted again only when the
// model or the sort changes; rows of equal keys keep their id order.
template <class Order, class Key>
const std::vector<int>& sortedRows(Order& order, const DualModel& m, size_t n, Key key) {
  int col = -1;
  bool asc = true;
  if (ImGuiTableSortSpecs* ss = ImGui::TableGetSortSpecs(); ss && ss->SpecsCount > 0)
    col = ss->Specs[0].ColumnIndex, asc = ss->Specs[0].SortDirection == ImGuiSortDirection_Ascending;
  if (order.model != &m || order.column != col || order.ascending != asc || order.rows.size() != n) {
    order.rows.resize(n);
    std::iota(order.rows.begin(), order.rows.end(), 0);
    if (col >= 0)
      std::stable_sort(order.rows.begin(), order.rows.end(), [&](int a, int b) {
        return asc ? key(a, col) < key(b, col) : key(a, col) > key(b, col);
      });
    order.model = &m, order.column = col, order.ascending = asc;
  }
  return order.rows;
}

}  // namespace

void Viewer::drawUi() {
  if (presenter_) {
    // The views, the lesson bar and the large overlays only (F5 or Esc leaves).
    drawViewOverlays();
    drawLessonBar();
    drawPresenterOverlays();
    if (show_help_) drawHelp();
    return;
  }
  drawMenu();
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, menu_h_), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(panel_w_, io.DisplaySize.y - menu_h_), ImGuiCond_Always);
  ImGui::Begin("##sidebar", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus);
  // The sidebar's right edge resizes it.
  {
    const float x = ImGui::GetWindowPos().x + ImGui::GetWindowWidth();
    const ImVec2 m = io.MousePos;
    if (std::abs(m.x - x) < 4 && m.y > menu_h_) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
  }
  panelModel();
  panelDisplay();
  panelGripper();
  panelPlanner();
  panelPairs();
  panelStep();
  panelValidity();
  panelOrigin();
  ImGui::End();
  drawViewOverlays();
  drawLessonBar();
  if (show_help_) drawHelp();
}

void Viewer::drawMenu() {
  if (!ImGui::BeginMainMenuBar()) return;
  menu_h_ = ImGui::GetWindowHeight();
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "O")) focus_open_ = true;
    if (ImGui::BeginMenu("Bundled models")) {
      for (const std::string& m : bundledModels())
        if (ImGui::MenuItem(fs::path(m).filename().c_str())) openFile(m);
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Recent", !settings_.recent.empty())) {
      const auto recent = settings_.recent;
      for (const std::string& r : recent)
        if (ImGui::MenuItem(r.c_str())) openFile(r);
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Screenshot", "S")) {
      screenshot_path_ = "dualgrasp-screenshot.png";
      screenshot_wait_ = 0;
    }
    if (ImGui::MenuItem("Quit")) quit_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Fit", "F")) fit();
    if (ImGui::MenuItem("Front", "1")) setView(0, 0);
    if (ImGui::MenuItem("Right side", "2")) setView(90, 0);
    if (ImGui::MenuItem("Top", "3")) setView(0, 89);
    if (ImGui::MenuItem("Back", "4")) setView(180, 0);
    if (ImGui::MenuItem("Default", "0")) setView(render::Rotation{}.azimuth_deg, render::Rotation{}.elevation_deg);
    if (ImGui::MenuItem("Presenter mode", "F5", presenter_)) setPresenter(!presenter_);
    const bool contrast = settings_.palette == render::palette::Scheme::high_contrast;
    if (ImGui::MenuItem("High-contrast palette", nullptr, contrast))
      setScheme(contrast ? render::palette::Scheme::standard : render::palette::Scheme::high_contrast);
    const bool arcball = settings_.rotation_mode == render::RotationMode::arcball;
    if (ImGui::MenuItem("Arcball rotation", "B", arcball))
      setRotationMode(arcball ? render::RotationMode::turntable : render::RotationMode::arcball);
    ImGui::Separator();
    for (const std::string& n : toggleNames()) {
      bool* b = findToggle(settings_.display, n);
      if (ImGui::MenuItem(n.c_str(), nullptr, b)) scenes_dirty_ = true, radius_valid_ = false;
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Lessons")) {
    for (const std::string& l : bundledLessons())
      if (ImGui::MenuItem(fs::path(l).stem().c_str())) {
        try {
          openLesson(readLesson(l));
        } catch (const std::exception& e) {
          error_ = e.what();
        }
      }
    ImGui::Separator();
    if (ImGui::MenuItem("Next step", "PgDn", false, lesson_.has_value())) lessonGo(lesson_target_ + 1);
    if (ImGui::MenuItem("Previous step", "PgUp", false, lesson_.has_value())) lessonGo(lesson_target_ - 1);
    if (ImGui::MenuItem("Close lesson", nullptr, false, lesson_.has_value())) closeLesson();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keys and mouse", "H", show_help_)) show_help_ = !show_help_;
    ImGui::EndMenu();
  }
  ImGui::SameLine(ImGui::GetWindowWidth() - 330 * ui_scale_);
  // The frame time says how this machine draws, not what the model is: a capture leaves it out,
  // so screenshots of the same state agree from one machine to the next.
  const bool frame_time = settings_.display.frame_time && screenshot_path_.empty();
  const char* busy = loader_.pending() ? "loading..." : job_.running() ? "planning..." : "";
  if (frame_time) ImGui::TextColored(kDim, "%s  %.1f ms/frame", busy, frame_ms_);
  else ImGui::TextColored(kDim, "%s", busy);
  ImGui::EndMainMenuBar();
}

void Viewer::panelModel() {
  if (!ImGui::CollapsingHeader("Model", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (focus_open_) {
    ImGui::SetKeyboardFocusHere();
    focus_open_ = false;
  }
  ImGui::SetNextItemWidth(-70 * ui_scale_);
  const bool enter = ImGui::InputTextWithHint("##open", "path (Tab completes)", &open_buffer_,
                                              ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_CallbackCompletion,
                                              completePath);
  ImGui::SameLine();
  if ((ImGui::Button("Open") || enter) && !open_buffer_.empty()) openFile(open_buffer_);
  if (loader_.pending()) {
    ImGui::TextColored(kDim, "loading %s ... %.1f s", fs::path(loader_.pendingPath()).filename().c_str(), loader_.seconds());
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel##load")) cancelLoad();
  }
  if (!model_) {
    ImGui::TextWrapped("Open a mesh (OBJ, STL, PLY, OFF, glTF): type a path, drop a file on the window, or pick a bundled model in File.");
    return;
  }
  const DualModel& m = *model_;
  // The file name only: the folder is the user's machine, not the model (and screenshots are shared).
  ImGui::TextWrapped("%s", std::filesystem::path(path_).filename().string().c_str());
  if (isPolygonFile(m.source)) {
    // A polygon is modelled as its prism (core/polygon.h): say both.
    const PolygonSection sec = polygonSection(m);
    ImGui::Text("polygon: %zu edges, %zu vertices", sec.edges.size(), sec.vertices.size());
    ImGui::TextColored(kDim, "modelled as its prism: faces %zu  vertices %zu  edges %zu", m.faces.size(), m.vertices.size(),
                       m.edges.size());
  } else {
    ImGui::Text("faces %zu  vertices %zu  edges %zu", m.faces.size(), m.vertices.size(), m.edges.size());
  }
  ImGui::Text("%s, volume %.4g, diagonal %.4g", m.convex ? "convex" : "concave", m.volume, m.diagonal);
  if (m.bodies > 1) {
    int body = m.body;
    ImGui::SetNextItemWidth(120 * ui_scale_);
    if (ImGui::InputInt("body", &body) && body >= 0 && body < m.bodies) openFile(path_, body);
    ImGui::SameLine();
    ImGui::TextColored(kDim, "of %d", m.bodies);
  }
  {
    int rest = m.rest_face;
    ImGui::SetNextItemWidth(120 * ui_scale_);
    if (ImGui::InputInt("resting face", &rest, 1, 1, ImGuiInputTextFlags_EnterReturnsTrue) && rest >= -1 &&
        rest < int(m.faces.size())) {
      ModelOptions mo = model_options_;
      mo.rest_face = rest;
      rebuildModel(mo);
    }
    ImGui::SameLine();
    ImGui::TextColored(kDim, "%s", m.rest_face >= 0 ? m.faces[size_t(m.rest_face)].name.c_str() : "(constructed)");
  }
  panelTables();
}

void Viewer::panelPlaneTables() {
  // The 2-D mode's tables (§3.1 in the plane): the edges with their dual points, the vertices
  // with their dual lines; rows link to both views as the 3-D tables' do.
  const DualModel& m = *model_;
  const PolygonSection s = polygonSection(m);
  const ImGuiTableFlags fl = ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersOuter |
                             ImGuiTableFlags_Resizable | ImGuiTableFlags_SizingStretchProp;
  if (ImGui::TreeNode("Edge table (2-D)")) {
    if (ImGui::BeginTable("edges2d", 4, fl, ImVec2(0, 180 * ui_scale_))) {
      for (const char* c : {"edge", "dual point (u, v)", "sign", "distance"}) ImGui::TableSetupColumn(c);
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableHeadersRow();
      for (int f : s.edges) {
        const Face& x = m.faces[size_t(f)];
        featureCell(x.name, Link{f, -1, -1}, f, selected_, table_hover_);
        ImGui::TableNextColumn();
        ImGui::Text("(%s, %s)", num(x.dual.x()).c_str(), num(x.dual.y()).c_str());
        ImGui::TableNextColumn();
        ImGui::TextColored(x.sign > 0 ? kGood : kBad, "%s", x.sign > 0 ? "+" : "-");
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(num(planeDistance(x.dual), 4).c_str());
      }
      ImGui::EndTable();
    }
    ImGui::TreePop();
  }
  if (ImGui::TreeNode("Vertex table (2-D)")) {
    if (ImGui::BeginTable("vertices2d", 3, fl, ImVec2(0, 180 * ui_scale_))) {
      for (const char* c : {"vertex", "position", "dual line through"}) ImGui::TableSetupColumn(c);
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableHeadersRow();
      for (int e : s.vertices) {
        const Edge& x = m.edges[size_t(e)];
        const Vec3 q = s.point(m, e);
        featureCell(edgeLabel(m, e), Link{-1, -1, e}, e, selected_, table_hover_);
        ImGui::TableNextColumn();
        ImGui::Text("(%s, %s)", num(q.x()).c_str(), num(q.y()).c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%s', %s'", faceLabel(m, x.faces[0]).c_str(), faceLabel(m, x.faces[1]).c_str());
      }
      ImGui::EndTable();
    }
    ImGui::TreePop();
  }
}

void Viewer::panelTables() {
  const DualModel& m = *model_;
  if (settings_.display.plane) {
    panelPlaneTables();
    return;
  }
  if (ImGui::TreeNode("Face table")) {
    static const char* cols[] = {"face", "dual point", "sign", "distance", "hull"};
    const ImGuiTableFlags fl = ImGuiTableFlags_Sortable | ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg |
                               ImGuiTableFlags_BordersOuter | ImGuiTableFlags_Resizable | ImGuiTableFlags_SizingStretchProp;
    if (ImGui::BeginTable("faces", 5, fl, ImVec2(0, 180 * ui_scale_))) {
      for (const char* c : cols) ImGui::TableSetupColumn(c);
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableNextRow(ImGuiTableRowFlags_Headers);
      for (int k = 0; k < 5; ++k) {
        ImGui::TableSetColumnIndex(k);
        ImGui::TableHeader(cols[k]);
        if (k == 1) glossaryHover({"dual point"});
        if (k == 2) glossaryHover({"sign"});
        if (k == 4) glossaryHover({"hull"});
      }
      const std::vector<int>& order = sortedRows(face_order_, m, m.faces.size(), [&](int f, int col) {
        const Face& x = m.faces[size_t(f)];
        return col == 1 ? x.dual.norm() : col == 2 ? double(x.sign) : col == 3 ? planeDistance(x.dual) : col == 4 ? double(x.on_hull) : double(f);
      });
      ImGuiListClipper clip;
      clip.Begin(int(order.size()));
      while (clip.Step())
        for (int row = clip.DisplayStart; row < clip.DisplayEnd; ++row) {
          const int f = order[size_t(row)];
          const Face& x = m.faces[size_t(f)];
          featureCell(x.name, Link{f, -1, -1}, f, selected_, table_hover_);
          ImGui::TableNextColumn();
          ImGui::TextUnformatted(vec(x.dual).c_str());  // num: no "-0"
          ImGui::TableNextColumn();
          ImGui::TextColored(x.sign > 0 ? kGood : kBad, "%s", x.sign > 0 ? "+" : "-");
          ImGui::TableNextColumn();
          ImGui::TextUnformatted(num(planeDistance(x.dual), 4).c_str());
          ImGui::TableNextColumn();
          ImGui::Text("%s", x.on_hull ? "yes" : "");
        }
      ImGui::EndTable();
    }
    ImGui::TreePop();
  }
  if (ImGui::TreeNode("Vertex table")) {
    const ImGuiTableFlags fl = ImGuiTableFlags_Sortable | ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg |
                               ImGuiTableFlags_BordersOuter | ImGuiTableFlags_Resizable | ImGuiTableFlags_SizingStretchProp;
    if (ImGui::BeginTable("vertices", 3, fl, ImVec2(0, 180 * ui_scale_))) {
      ImGui::TableSetupColumn("vertex");
      ImGui::TableSetupColumn("position");
      ImGui::TableSetupColumn("faces (dual face)");
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableHeadersRow();
      const std::vector<int>& order = sortedRows(vertex_order_, m, m.vertices.size(), [&](int v, int col) {
        const Vertex& x = m.vertices[size_t(v)];
        return col == 1 ? x.position.norm() : col == 2 ? double(x.faces.size()) : double(v);
      });
      ImGuiListClipper clip;
      clip.Begin(int(order.size()));
      while (clip.Step())
        for (int row = clip.DisplayStart; row < clip.DisplayEnd; ++row) {
          const int v = order[size_t(row)];
          const Vertex& x = m.vertices[size_t(v)];
          featureCell(vertexLabel(m, v), Link{-1, v, -1}, v, selected_, table_hover_);
          ImGui::TableNextColumn();
          ImGui::TextUnformatted(vec(x.position).c_str());
          ImGui::TableNextColumn();
          std::string fs;
          for (int f : x.faces) fs += (fs.empty() ? "" : " ") + faceLabel(m, f);
          ImGui::TextUnformatted(fs.c_str());
        }
      ImGui::EndTable();
    }
    ImGui::TreePop();
  }
}

void Viewer::panelDisplay() {
  if (!ImGui::CollapsingHeader("Display")) return;
  if (model_ && isPolygonFile(model_->source)) {
    // A polygon: its 2-D picture, or the prism it is modelled as (core/polygon.h).
    int dims = settings_.display.plane ? 2 : 3;
    ImGui::TextUnformatted("polygon:");
    ImGui::SameLine();
    bool changed = ImGui::RadioButton("2-D (plane)", &dims, 2);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("3-D (its prism)", &dims, 3);
    if (changed) setPlaneMode(dims == 2, nullptr);
  }
  int k = 0;
  for (const std::string& n : toggleNames()) {
    bool* b = findToggle(settings_.display, n);
    if (k++ % 3) ImGui::SameLine(float(k % 3 == 2 ? 1 : 2) * panel_w_ / 3.2f + (k % 3 == 0 ? panel_w_ / 3.2f : 0) * 0);
    if (ImGui::Checkbox(n.c_str(), b)) scenes_dirty_ = true, radius_valid_ = false;
    if (n == "gripper-models") glossaryHover({"G_o", "G_i"});
    if (n == "hull" || n == "polar") glossaryHover({"hull"});
  }
  int mode = int(settings_.rotation_mode);
  ImGui::TextUnformatted("rotation (B)");
  ImGui::SameLine();
  bool mode_changed = ImGui::RadioButton("turntable", &mode, int(render::RotationMode::turntable));
  ImGui::SameLine();
  mode_changed |= ImGui::RadioButton("arcball", &mode, int(render::RotationMode::arcball));
  if (mode_changed) setRotationMode(render::RotationMode(mode));
  // In arcball mode the sliders show the eye direction; moving one sets that view, roll levelled.
  const render::Rotation shown = render::withMode(rotation_, render::RotationMode::turntable);
  float az = float(shown.azimuth_deg), el = float(shown.elevation_deg);
  const bool az_moved = ImGui::SliderFloat("azimuth", &az, -180, 180, "%.0f deg");
  const bool el_moved = ImGui::SliderFloat("elevation", &el, -89, 89, "%.0f deg");
  if (az_moved || el_moved) setView(az, el);
  float z0 = float(views_[0].zoom), z1 = float(views_[1].zoom);
  if (ImGui::SliderFloat("real zoom", &z0, 0.1f, 20, "%.2f", ImGuiSliderFlags_Logarithmic)) views_[0].zoom = z0;
  if (ImGui::SliderFloat("dual zoom", &z1, 0.1f, 20, "%.2f", ImGuiSliderFlags_Logarithmic)) views_[1].zoom = z1;
  if (ImGui::Button("Fit (F)")) fit();
  // 4x MSAA costs a software rasterizer (llvmpipe) most of a frame: "auto" gives it 1x.
  static const int counts[] = {0, 1, 2, 4, 8};
  const std::string auto_label = "auto (" + std::to_string(msaaFor(0, gl_renderer_)) + "x here)";
  const std::string now = settings_.msaa == 0 ? auto_label : std::to_string(settings_.msaa) + "x";
  ImGui::SetNextItemWidth(panel_w_ * 0.45f);
  if (ImGui::BeginCombo("anti-aliasing", now.c_str())) {
    for (int c : counts)
      if (ImGui::Selectable(c == 0 ? auto_label.c_str() : (std::to_string(c) + "x MSAA").c_str(), settings_.msaa == c))
        settings_.msaa = c;
    ImGui::EndCombo();
  }
  if (softwareRenderer(gl_renderer_)) ImGui::TextColored(kDim, "software rasterizer: %s", gl_renderer_.c_str());
}

void Viewer::panelGripper() {
  if (!ImGui::CollapsingHeader("Gripper")) return;
  const auto& presets = gripperPresets();
  const std::string current = settings_.gripper.empty() ? "default (scaled to the object)" : settings_.gripper;
  if (ImGui::BeginCombo("gripper", current.c_str())) {
    if (ImGui::Selectable("default (scaled to the object)", settings_.gripper.empty())) settings_.gripper.clear(), resolveGripperChoice();
    for (const GripperPreset& p : presets)
      if (ImGui::Selectable(p.name.c_str(), settings_.gripper == p.name)) settings_.gripper = p.name, resolveGripperChoice();
    ImGui::EndCombo();
  }
  ImGui::SetNextItemWidth(-60 * ui_scale_);
  ImGui::InputTextWithHint("##gfile", "gripper JSON file", &gripper_file_buffer_);
  ImGui::SameLine();
  if (ImGui::Button("Load")) {
    const std::string old = settings_.gripper;
    settings_.gripper = gripper_file_buffer_;
    resolveGripperChoice();
    if (!error_.empty()) settings_.gripper = old;
  }
  static const char* units[] = {"mm", "cm", "m", "in"};
  int u = int(std::find(std::begin(units), std::end(units), settings_.unit) - std::begin(units));
  if (u >= 4) u = 0;
  if (ImGui::Combo("mesh unit", &u, units, 4)) settings_.unit = units[u], resolveGripperChoice();
  struct Dim {
    const char* name;
    double GripperParams::*member;
  };
  static const Dim dims[] = {{"max opening", &GripperParams::max_opening},     {"min opening", &GripperParams::min_opening},
                             {"finger length", &GripperParams::finger_length}, {"finger width", &GripperParams::finger_width},
                             {"finger thickness", &GripperParams::finger_thickness}, {"palm depth", &GripperParams::palm_depth},
                             {"palm width", &GripperParams::palm_width},       {"pad length", &GripperParams::pad_length}};
  for (const Dim& d : dims) {
    double v = gripper_.*d.member;
    if (ImGui::InputDouble(d.name, &v, 0, 0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue) && std::isfinite(v) && v >= 0) {
      GripperParams g = gripper_;
      g.*d.member = v;
      try {
        validateGripper(g, "gripper");
        g.name = "custom";
        gripper_ = g;
        plan_stale_ = plan_.has_value();
      } catch (const std::exception& e) {
        error_ = e.what();
      }
    }
  }
  if (!gripper_note_.empty()) ImGui::TextColored(kDim, "%s", gripper_note_.c_str());
}

void Viewer::panelPlanner() {
  if (!ImGui::CollapsingHeader("Planner", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::SetNextItemWidth(110 * ui_scale_);
  ImGui::InputInt("rolls", &settings_.rolls);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110 * ui_scale_);
  ImGui::InputInt("points/pair", &settings_.points_per_pair);
  settings_.rolls = std::clamp(settings_.rolls, 1, kMaxRolls);
  settings_.points_per_pair = std::clamp(settings_.points_per_pair, 1, kMaxPointsPerPair);
  float pf = float(settings_.pad_fraction);
  ImGui::SetNextItemWidth(110 * ui_scale_);
  if (ImGui::SliderFloat("pad fraction", &pf, 0, 1, "%.2f")) settings_.pad_fraction = pf;
  if (ImGui::TreeNode("Tolerances (x diagonal, radians)")) {
    Tolerances t = model_options_.tolerances;
    bool changed = false;
    changed |= ImGui::InputDouble("parallel angle", &t.parallel_angle, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue);
    changed |= ImGui::InputDouble("on plane", &t.on_plane, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue);
    changed |= ImGui::InputDouble("coplanar angle", &t.coplanar_angle, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue);
    changed |= ImGui::InputDouble("coplanar offset", &t.coplanar_offset, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue);
    changed |= ImGui::InputDouble("plane clearance", &t.plane_clearance, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue);
    if (changed && mesh_) {
      ModelOptions mo = model_options_;
      mo.tolerances = t;
      rebuildModel(mo);
    }
    ImGui::TreePop();
  }
  if (job_.running()) {
    ImGui::ProgressBar(float(job_.progress()), ImVec2(-80 * ui_scale_, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) job_.cancel();
    ImGui::Text("%.1f s", job_.seconds());
  } else {
    ImGui::BeginDisabled(!model_);
    if (ImGui::Button("Run planner (R)")) {
      try {
        startPlanner();
      } catch (const std::exception& e) {
        error_ = e.what();
      }
    }
    ImGui::EndDisabled();
    if (plan_stale_) {
      ImGui::SameLine();
      ImGui::TextColored(kBad, "settings changed since the run");
    }
  }
  if (!plan_error_.empty()) ImGui::TextColored(kBad, "planner error: %s", plan_error_.c_str());
  if (!planMatchesModel()) return;
  const PlanCounts& c = plan_->counts;
  ImGui::Text("%s in %.2f s", plan_->cancelled ? "cancelled" : "done", plan_seconds_);
  ImGui::Text("FC %lld -> FPO %lld (ch %lld, d %lld, s %lld)", c.candidate_pairs, c.suitable_pairs, c.suitable_ch, c.suitable_d,
              c.suitable_s);
  glossaryHover({"FC", "FPO", "FPO_ch", "FPO_d", "FPO_s"});
  ImGui::Text("overlap %lld -> points %lld -> poses %lld -> valid %lld", c.pairs_with_overlap, c.points, c.poses, c.valid);
  long long most = 1;
  for (const auto& [r, n] : c.rejected) most = std::max(most, n);
  for (const auto& [r, n] : c.rejected) {
    if (n == 0) continue;
    char label[64];
    std::snprintf(label, sizeof label, "%lld", n);
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram, ImGui::ColorConvertU32ToFloat4(reasonColor(r)));
    ImGui::ProgressBar(float(double(n) / double(most)), ImVec2(panel_w_ * 0.45f, 0), label);
    ImGui::PopStyleColor();
    ImGui::SameLine();
    ImGui::Text("%s (%d)", reasonName(r), reasonCriterion(r));
  }
  // The same lines as `dualgrasp plan` prints when nothing is valid.
  if (!options_.no_grasp_hints) return;
  for (const std::string& h : options_.no_grasp_hints(*plan_model_, plan_gripper_, settings_.unit, c)) {
    ImGui::PushStyleColor(ImGuiCol_Text, kBad);
    ImGui::TextWrapped("why: %s", h.c_str());
    ImGui::PopStyleColor();
  }
}

void Viewer::panelPairs() {
  if (!planMatchesModel() || !ImGui::CollapsingHeader("Pairs", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const DualModel& m = *model_;
  const ImGuiTableFlags fl = ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersOuter |
                             ImGuiTableFlags_Resizable | ImGuiTableFlags_SizingStretchProp;
  if (ImGui::BeginTable("pairs", 7, fl, ImVec2(0, 160 * ui_scale_))) {
    const char* cols[] = {"#", "pair", "set", "width", "rank", "overlap", "valid"};
    for (const char* c : cols) ImGui::TableSetupColumn(c);
    ImGui::TableSetupScrollFreeze(0, 1);
    // The headers one by one, so the thesis's terms among them explain themselves on hover.
    ImGui::TableNextRow(ImGuiTableRowFlags_Headers);
    for (int k = 0; k < 7; ++k) {
      ImGui::TableSetColumnIndex(k);
      ImGui::TableHeader(cols[k]);
      if (k == 2) glossaryHover({"FPO_ch", "FPO_d", "FPO_s"});
      if (k == 4) glossaryHover({"rank"});
      if (k == 5) glossaryHover({"overlap polygon"});
    }
    // The rows the step panel's filter admits, so the table and the step controls agree.
    const std::vector<int> rows = admittedPairs(*plan_, pair_filter_);
    ImGuiListClipper clip;
    clip.Begin(int(rows.size()));
    while (clip.Step())
      for (int row = clip.DisplayStart; row < clip.DisplayEnd; ++row) {
        const int k = rows[size_t(row)];
        const PairResult& p = plan_->pairs[size_t(k)];
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::PushID(k);
        if (ImGui::Selectable(std::to_string(k).c_str(), step_.pair == k, ImGuiSelectableFlags_SpanAllColumns)) setStep({k, 0, 0});
        ImGui::PopID();
        ImGui::TableNextColumn();
        ImGui::Text("%s-%s", faceLabel(m, p.fi).c_str(), faceLabel(m, p.fj).c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%s", pairSetName(p.set));
        ImGui::TableNextColumn();
        ImGui::Text("%.4g", p.verdict.spacing);
        ImGui::TableNextColumn();
        ImGui::Text("%.4g", p.rank_key);
        ImGui::TableNextColumn();
        ImGui::Text("%.4g", p.overlap.area);
        ImGui::TableNextColumn();
        ImGui::TextColored(p.valid_poses > 0 ? kGood : kDim, "%d/%d", p.valid_poses, p.poses);
      }
    ImGui::EndTable();
  }
}

void Viewer::panelStep() {
  if (!planMatchesModel() || step_.pair < 0 || !ImGui::CollapsingHeader("Step", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const PairResult& p = plan_->pairs[size_t(step_.pair)];
  ImGui::Text("pair %d of %zu: %s-%s", step_.pair, plan_->pairs.size(), faceLabel(*model_, p.fi).c_str(), faceLabel(*model_, p.fj).c_str());
  panelPairFilter();
  if (ImGui::ArrowButton("pp", ImGuiDir_Left)) setStep(stepPair(*plan_, step_, -1, pair_filter_));
  ImGui::SameLine();
  if (ImGui::ArrowButton("np", ImGuiDir_Right)) setStep(stepPair(*plan_, step_, 1, pair_filter_));
  ImGui::SameLine();
  ImGui::Text("pair");
  ImGui::SameLine();
  if (ImGui::ArrowButton("ppt", ImGuiDir_Up)) setStep(stepPoint(*plan_, step_, -1));
  ImGui::SameLine();
  if (ImGui::ArrowButton("npt", ImGuiDir_Down)) setStep(stepPoint(*plan_, step_, 1));
  ImGui::SameLine();
  ImGui::Text("point %d of %zu", step_.point, p.points.size());
  int roll = step_.roll;
  const int n = std::max(1, plan_options_.rolls);
  // The value beside the slider, not in it, where the grab would cover it.
  ImGui::SetNextItemWidth(panel_w_ * 0.45f);
  if (ImGui::SliderInt("##roll", &roll, 0, n - 1, "")) setStep({step_.pair, step_.point, roll});
  ImGui::SameLine();
  ImGui::Text("roll %d = %s deg", step_.roll, num(rollDegrees(step_.roll, n), 4).c_str());
  if (ImGui::Button("[")) setStep(stepRoll(plan_options_, step_, -1));
  ImGui::SameLine();
  if (ImGui::Button("]")) setStep(stepRoll(plan_options_, step_, 1));
  ImGui::SameLine();
  if (ImGui::Button(playing_ ? "Pause (space)" : "Play (space)")) playing_ = !playing_;
  ImGui::SameLine();
  if (ImGui::Button("Next valid (N)"))
    if (auto s = nextValidPose(*plan_, plan_options_, step_, pair_filter_)) setStep(*s);
  drawRollDiagram();
}

void Viewer::panelPairFilter() {
  // Valid only, one FPO set (§7.1.2), one face: the step controls and the pairs table show only
  // the pairs that pass all that are set.
  PairFilter f = pair_filter_;
  bool changed = ImGui::Checkbox("valid only", &f.valid_only);
  ImGui::SameLine();
  const char* sets[] = {"any set", "FPO_ch", "FPO_d", "FPO_s"};
  int set = f.set ? int(*f.set) + 1 : 0;
  ImGui::SetNextItemWidth(panel_w_ * 0.22f);
  if (ImGui::Combo("##set", &set, sets, 4)) {
    f.set = set == 0 ? std::nullopt : std::optional<PairSet>(PairSet(set - 1));
    changed = true;
  }
  glossaryHover({"FPO_ch", "FPO_d", "FPO_s"});
  ImGui::SameLine();
  ImGui::SetNextItemWidth(panel_w_ * 0.16f);
  if (ImGui::InputTextWithHint("face##filter", "any", filter_face_text_, sizeof filter_face_text_,
                               ImGuiInputTextFlags_EnterReturnsTrue)) {
    const std::string t = filter_face_text_;
    const int k = t.empty() ? -1 : findFace(*model_, t);
    if (t.empty() || k >= 0) {
      f.face = k;
      changed = true;
    } else {
      message_ = "pair filter: no face '" + t + "' (a face name or id)";
    }
  }
  if (changed) setPairFilter(f);
  if (pair_filter_.any()) {
    const size_t n = admittedPairs(*plan_, pair_filter_).size();
    ImGui::TextColored(n ? kDim : kBad, "%zu of %zu pairs pass: %s", n, plan_->pairs.size(),
                       describe(pair_filter_, *model_).c_str());
  }
}

void Viewer::drawRollDiagram() {
  if (sweep_.empty()) return;
  // A ring of roll sectors: green valid, coloured by the failing reason; the current roll ringed.
  const float r = 46 * ui_scale_;
  ImVec2 o = ImGui::GetCursorScreenPos();
  const ImVec2 c(o.x + r + 6, o.y + r + 6);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const int n = int(sweep_.size());
  std::map<Reason, int> seen;
  for (int k = 0; k < n; ++k) {
    // Roll 0 (approach from above) at the top, increasing clockwise.
    const float a0 = float(2 * std::numbers::pi * (k - 0.5) / n - std::numbers::pi / 2), a1 = float(2 * std::numbers::pi * (k + 0.5) / n - std::numbers::pi / 2);
    dl->PathArcTo(c, r, a0, a1, 6);
    dl->PathArcTo(c, r * 0.55f, a1, a0, 6);
    dl->PathFillConvex(reasonColor(sweep_[size_t(k)].reason));
    ++seen[sweep_[size_t(k)].reason];
  }
  // The valid-roll intervals, ends to 0.01°, as dark arcs just outside the ring.
  for (const RollInterval& iv : sweep_intervals_) {
    const float b0 = float(2 * std::numbers::pi * iv.start_deg / 360 - std::numbers::pi / 2), b1 = float(2 * std::numbers::pi * iv.end_deg / 360 - std::numbers::pi / 2);
    dl->PathArcTo(c, r * 1.08f, b0, b1, std::max(8, int(iv.length() / 4)));
    dl->PathStroke(IM_COL32(20, 110, 40, 255), 0, 3.0f * ui_scale_);
  }
  const float a = float(2 * std::numbers::pi * step_.roll / n - std::numbers::pi / 2);
  dl->AddLine(c, ImVec2(c.x + std::cos(a) * r * 1.1f, c.y + std::sin(a) * r * 1.1f), IM_COL32(0, 0, 0, 255), 2.5f * ui_scale_);
  ImGui::Dummy(ImVec2(2 * r + 12, 2 * r + 12));
  ImGui::SameLine();
  ImGui::BeginGroup();
  ImGui::TextColored(kDim, "rolls at this point");
  for (const auto& [reason, count] : seen) {
    ImGui::ColorButton(reasonName(reason), ImGui::ColorConvertU32ToFloat4(reasonColor(reason)),
                       ImGuiColorEditFlags_NoTooltip, ImVec2(10 * ui_scale_, 10 * ui_scale_));
    ImGui::SameLine();
    ImGui::Text("%s %d", reason == Reason::none ? "valid" : reasonName(reason), count);
  }
  for (const RollInterval& iv : sweep_intervals_) {
    if (iv.full) ImGui::Text("valid: every roll");
    else ImGui::Text("valid: %.2f to %.2f deg", iv.start_deg, iv.end_deg);
  }
  ImGui::EndGroup();
}

void Viewer::panelValidity() {
  if (!planMatchesModel() || step_.pair < 0 || !ImGui::CollapsingHeader("Validity", ImGuiTreeNodeFlags_DefaultOpen)) return;
  static const char* names[] = {"1 suitable pair", "2 overlap", "3 pads, no contact", "4 table"};
  for (int k = 0; k < 4; ++k) {
    const CriterionResult& c = report_.criteria[size_t(k)];
    ImGui::TextColored(c.passed ? kGood : kBad, "%s %s", c.passed ? "pass" : "FAIL", names[k]);
    glossaryHover(criterionWords(k).terms);
    ImGui::Indent();
    ImGui::TextWrapped("%s", c.text.c_str());
    ImGui::Unindent();
  }
  ImGui::TextColored(report_.valid ? kGood : kBad, "%s", report_.valid ? "valid grasp" : "not a valid grasp");
}

void Viewer::panelOrigin() {
  if (!model_ || !ImGui::CollapsingHeader("Dualization origin")) return;
  const DualModel& m = *model_;
  const Vec3 o = m.frame.origin_in_file;
  // x, y, z in the file frame; typed values apply on Enter (each keystroke would try a new
  // origin), while the handle in the real view drags it live.
  ImGui::TextWrapped("The point the dual is taken about (%s 3.2); drag the ring in the real view (Shift: along one axis).",
                     "\xc2\xa7");
  ImGui::PushID("origin");
  ImGui::SetNextItemWidth(std::max(120.0f, ImGui::GetContentRegionAvail().x - 110 * ui_scale_));
  if (ImGui::InputFloat3("##xyz", origin_field_.data(), "%.4g", ImGuiInputTextFlags_EnterReturnsTrue)) {
    std::string why;
    setDualizationOrigin(Vec3(origin_field_[0], origin_field_[1], origin_field_[2]), &why);
  }
  if (!ImGui::IsItemActive()) origin_field_ = {float(o.x()), float(o.y()), float(o.z())};
  ImGui::SameLine();
  ImGui::TextUnformatted(("file, " + settings_.unit).c_str());
  if (ImGui::Button("Reset to centroid")) {
    std::string why;
    setDualizationOrigin(std::nullopt, &why);
  }
  ImGui::PopID();
  if (!origin_message_.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(kBad, "refused: %s", origin_message_.c_str());
    ImGui::PopTextWrapPos();
  }
  // Only a move the clearance rule made itself is reported as one.
  if (m.frame.origin_shift > 0)
    ImGui::TextColored(kDim, "centroid too close to a face plane: moved %.3g %s", m.frame.origin_shift, settings_.unit.c_str());
  if (const PairSetCounts* c = pairCounts())
    ImGui::Text("FPO_ch %lld  FPO_d %lld  FPO_s %lld%s", c->ch, c->d, c->s, pairCountsFresh() ? "" : " (updating)");
  glossaryHover({"FPO_ch", "FPO_d", "FPO_s"});
  if (signs_model_ != &m) {
    plus_signs_ = 0;
    for (const Face& f : m.faces) plus_signs_ += f.sign > 0;
    signs_model_ = &m;
  }
  ImGui::Text("signs: %d +, %zu -", plus_signs_, m.faces.size() - size_t(plus_signs_));
  glossaryHover({"sign", "dualization origin"});
}

void Viewer::drawViewOverlays() {
  const ImGuiWindowFlags fl = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                              ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                              ImGuiWindowFlags_NoInputs;
  // The splitter between the views.
  ImGui::GetBackgroundDrawList()->AddRectFilled(ImVec2(split_x_ - 2, menu_h_), ImVec2(split_x_ + 2, ImGui::GetIO().DisplaySize.y),
                                                IM_COL32(190, 190, 195, 255));
  if (!model_) {
    const auto& r = views_[0].rect;
    ImGui::SetNextWindowPos(ImVec2(r[0] + 20, r[1] + 40), ImGuiCond_Always);
    ImGui::Begin("##empty", nullptr, fl);
    ImGui::Text("No model. Type a path in the Model panel, drop a file here,\nor pick File > Bundled models. H: help");
    ImGui::End();
  }
  drawOriginHandle();
  drawVerdictCard();
  if (!origin_message_.empty()) {
    // A refused origin: along the real view's bottom edge, where no legend is (the real view's
    // legend sits top left, the dual view's bottom left), above the loading line.
    const auto& r = views_[0].rect;
    const float above = loader_.pending() ? 40 * ui_scale_ : 0;
    ImGui::SetNextWindowPos(ImVec2(r[0] + 12, r[1] + r[3] - 12 - above), ImGuiCond_Always, ImVec2(0, 1));
    ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(std::max(120.0f, r[2] - 24), 200));
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(1.0f, 0.90f, 0.88f, 0.96f));
    ImGui::Begin("##origin-refused", nullptr, fl);
    ImGui::PushTextWrapPos(std::max(120.0f, r[2] - 40));
    ImGui::TextColored(kBad, "origin refused: %s", origin_message_.c_str());
    ImGui::PopTextWrapPos();
    ImGui::End();
    ImGui::PopStyleColor();
  }
  if (loader_.pending()) {
    // The previous model stays drawn (and usable) until the new one is in.
    const auto& r = views_[0].rect;
    ImGui::SetNextWindowPos(ImVec2(r[0] + 12, r[1] + r[3] - 12), ImGuiCond_Always, ImVec2(0, 1));
    ImGui::SetNextWindowBgAlpha(0.9f);
    ImGui::Begin("##loading", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                                            ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
    ImGui::Text("loading %s ... %.1f s", fs::path(loader_.pendingPath()).filename().c_str(), loader_.seconds());
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) cancelLoad();
    ImGui::End();
  }
  if (!error_.empty()) {
    const auto& r = views_[0].rect;
    ImGui::SetNextWindowPos(ImVec2(r[0] + 12, r[1] + 34), ImGuiCond_Always);
    ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(views_[0].rect[2] + views_[1].rect[2] - 30, 400));
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(1.0f, 0.90f, 0.88f, 0.96f));
    ImGui::Begin("##error", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
    ImGui::PushTextWrapPos(views_[0].rect[2] + views_[1].rect[2] - 60);
    ImGui::TextColored(kBad, "Error: %s", error_.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::SmallButton("dismiss (Esc)")) error_.clear();
    ImGui::End();
    ImGui::PopStyleColor();
  }
  // Not in presenter mode: the status line (load and planner times) is the panels', not the
  // audience's; else the card's header says it.
  const bool status_shown = (!message_.empty() || planMatchesModel()) && !verdictShown() && !presenter_;
  if (status_shown) {
    const auto& r = views_[1].rect;
    ImGui::SetNextWindowPos(ImVec2(r[0] + r[2] - 8, r[1] + r[3] - 8), ImGuiCond_Always, ImVec2(1, 1));
    ImGui::SetNextWindowBgAlpha(0.0f);
    ImGui::Begin("##status", nullptr, fl);
    ImGui::TextColored(kDim, "%s", message_.c_str());
    ImGui::End();
  }
  // The tooltip: the table entry of what is under the cursor (or forced by the script).
  const Link tip = forced_hover_ ? *forced_hover_ : view_hover_;
  if (model_ && !tip.empty() && !presenter_) {  // presenter mode names it in large type
    if (forced_hover_ || bench_cursor_) {
      // Scripts have no mouse (`hover`, `hover-at`): pin the tooltip in the dual view's lower
      // left corner, above the status line when that shows (a long tooltip would cover it), or,
      // when the dual view's legend sits in that corner, in the top right one.
      const auto& r = views_[1].rect;
      const bool legend_below = frame_.panels.size() > 1 && frame_.panels[1].shown && frame_.panels[1].corner == 2;
      const float lift = status_shown ? ImGui::GetTextLineHeightWithSpacing() + 12 : 0.0f;
      if (legend_below)
        ImGui::SetNextWindowPos(ImVec2(r[0] + r[2] - 12, r[1] + 12), ImGuiCond_Always, ImVec2(1, 0));
      else
        ImGui::SetNextWindowPos(ImVec2(r[0] + 12, r[1] + r[3] - 12 - lift), ImGuiCond_Always, ImVec2(0, 1));
      ImGui::Begin("##pinned", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                            ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoInputs);
      ImGui::TextUnformatted(describeLink(*model_, tip).c_str());
      ImGui::End();
    } else {
      ImGui::SetTooltip("%s", describeLink(*model_, tip).c_str());
    }
  }
}

void Viewer::drawHelp() {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(size.x / 2, size.y / 2), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.95f);
  ImGui::Begin("Keys and mouse (H closes)", &show_help_, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
  static const char* rows[][2] = {
      {"left drag", "orbit: turntable or arcball (both views share the rotation)"},
      {"drag the ring at the origin", "move the dualization origin (Shift: along one axis); the dual follows"},
      {"B", "switch the rotation: turntable (up stays up) / arcball (free, with roll)"},
      {"right / middle / shift+left drag", "pan the view under the cursor"},
      {"wheel", "zoom toward the cursor (per view)"},
      {"click", "select a face, vertex or edge; its dual lights up"},
      {"hover", "face <-> dual point, vertex <-> dual face, edge <-> dual edge"},
      {"drag the grey bar", "move the split between the views"},
      {"drop a file", "open it (loads in the background; the old model stays until then)"},
      {"Left / Right", "previous / next pair (with a lesson open: previous / next step)"},
      {"PgUp / PgDn", "previous / next lesson step (a presentation clicker)"},
      {"Shift+Left / Right", "previous / next pair while a lesson is open"},
      {"Up / Down", "previous / next grasp point"},
      {"[ / ]", "previous / next roll"},
      {"space", "play the roll sweep"},
      {"N", "next valid pose"},
      {"R", "run the planner"},
      {"F", "fit both views"},
      {"1 2 3 4 0", "front, right, top, back, default view"},
      {"S", "screenshot (dualgrasp-DATE.png)"},
      {"O", "open: focus the path field"},
      {"F5", "presenter mode: full screen, panels hidden, large type (Esc leaves)"},
      {"PgUp / PgDn", "previous / next lesson step"},
      {"H", "this help"},
      {"Esc", "close help / cancel loading / cancel planning / dismiss the error"},
  };
  if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    for (const auto& r : rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r[0]);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r[1]);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

void Viewer::drawLessonBar() {
  if (!lesson_) {
    caption_box_ = caption_text_ = {};
    return;
  }
  // Across both views at the bottom of the window; the views end above it (layout). Its height
  // is computed here from the caption, so the bar fits it in the very frame it changes.
  const ImGuiIO& io = ImGui::GetIO();
  const ImGuiStyle& style = ImGui::GetStyle();
  ImFont* font = presenter_ && font_large_ ? font_large_ : ImGui::GetFont();
  const float font_px = font->FontSize * io.FontGlobalScale;
  const int n = int(lesson_->steps.size());
  const int shown = std::max(0, lesson_step_);
  const LessonStep& st = lesson_->steps[size_t(shown)];
  const bool title_line = shown > 0 && !st.title.empty();  // step 1's title is the lesson's
  std::vector<std::string> paragraphs;
  for (size_t a = 0; a <= st.caption.size();) {
    const size_t b = std::min(st.caption.find('\n', a), st.caption.size());
    paragraphs.push_back(st.caption.substr(a, b - a));
    a = b + 1;
  }
  const float x0 = views_[0].rect[0], w = views_[1].rect[0] + views_[1].rect[2] - x0;
  const float wrap = std::max(50.0f, w - 2 * style.WindowPadding.x);
  auto captionHeight = [&](float scale) {
    float h = 0;
    for (const std::string& p : paragraphs) h += font->CalcTextSizeA(font_px * scale, FLT_MAX, wrap, p.c_str()).y;
    return h + style.ItemSpacing.y * float(paragraphs.size() - 1);
  };
  // The caption in as large a type as fits in 42 % of the window's height.
  float scale = 1;
  while (scale > 0.5f && captionHeight(scale) > 0.42f * io.DisplaySize.y) scale -= 0.05f;
  const float head = font_px + 2 * style.FramePadding.y + style.ItemSpacing.y;  // the buttons' line
  const float h = 2 * style.WindowPadding.y + head + (title_line ? font_px + style.ItemSpacing.y : 0) + captionHeight(scale);
  ImGui::SetNextWindowPos(ImVec2(x0, io.DisplaySize.y), ImGuiCond_Always, ImVec2(0, 1));
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
  ImGui::Begin("##lesson", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                                       ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                       ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PushFont(font);
  ImGui::AlignTextToFramePadding();
  ImGui::Text("step %d / %d", shown + 1, n);
  ImGui::SameLine();
  // The buttons at the right end of the first line; the lesson's title, cut short with "..."
  // where it would run under them.
  const float bw = ImGui::CalcTextSize("< Previous (PgUp)Next (PgDn) >Close").x + 6 * style.FramePadding.x + 2 * style.ItemSpacing.x;
  const float room = ImGui::GetWindowContentRegionMax().x - bw - ImGui::GetCursorPosX() - style.ItemSpacing.x;
  std::string title = "  " + lesson_->title;
  if (ImGui::CalcTextSize(title.c_str()).x > room) {
    while (title.size() > 2 && ImGui::CalcTextSize((title + "...").c_str()).x > room) {
      title.pop_back();
      while (title.size() > 2 && (static_cast<unsigned char>(title.back()) & 0xC0) == 0x80) title.pop_back();  // whole UTF-8 sequences
      if (title.size() > 2 && static_cast<unsigned char>(title.back()) >= 0xC0) title.pop_back();
    }
    title += "...";
  }
  ImGui::TextColored(kDim, "%s", title.c_str());
  ImGui::SameLine(std::max(ImGui::GetCursorPosX(), ImGui::GetWindowContentRegionMax().x - bw));
  bool close = false;
  if (ImGui::Button("< Previous (PgUp)")) lessonGo(lesson_target_ - 1);
  ImGui::SameLine();
  if (ImGui::Button("Next (PgDn) >")) lessonGo(lesson_target_ + 1);
  ImGui::SameLine();
  if (ImGui::Button("Close")) close = true;
  if (title_line) ImGui::TextColored(kGood, "%s", st.title.c_str());
  ImGui::SetWindowFontScale(scale);
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + wrap);
  ImVec2 lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
  for (const std::string& p : paragraphs) {
    ImGui::TextUnformatted(p.c_str());
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    lo = ImVec2(std::min(lo.x, a.x), std::min(lo.y, a.y));
    hi = ImVec2(std::max(hi.x, b.x), std::max(hi.y, b.y));
  }
  ImGui::PopTextWrapPos();
  ImGui::SetWindowFontScale(1);
  ImGui::PopFont();
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  caption_box_ = {pos.x, pos.y, size.x, size.y};
  caption_text_ = {lo.x, lo.y, hi.x - lo.x, hi.y - lo.y};
  lesson_bar_h_ = size.y;
  ImGui::End();
  if (close) closeLesson();
}

void Viewer::drawPresenterOverlays() {
  // Large type over the views: bottom left of the real view what is shown and its verdict, bottom
  // left of the dual view the hovered feature (the tooltip's text), legible across a lecture room.
  const ImGuiWindowFlags fl = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                              ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                              ImGuiWindowFlags_NoInputs;
  if (font_large_) ImGui::PushFont(font_large_);
  auto box = [&](const char* id, int view, float width, auto&& body) {
    // At the bottom left of the view, clear of its legend (top left), at most `width` of the
    // view wide.
    const auto& r = views_[size_t(view)].rect;
    const float w = std::max(width * r[2] - 16, 200.0f);
    ImGui::SetNextWindowPos(ImVec2(r[0] + 8, r[1] + r[3] - 8), ImGuiCond_Always, ImVec2(0, 1));
    ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(w, std::max(r[3] * 0.4f, 50.0f)));
    ImGui::SetNextWindowBgAlpha(0.88f);
    ImGui::Begin(id, nullptr, fl);
    ImGui::PushTextWrapPos(w - 2 * ImGui::GetStyle().WindowPadding.x);
    body();
    ImGui::PopTextWrapPos();
    ImGui::End();
  };
  if (model_) {
    box("##verdict", 0, 1.0f, [&] {
      if (planMatchesModel() && step_.pair >= 0) {
        const PairResult& p = plan_->pairs[size_t(step_.pair)];
        ImGui::Text("pair %s-%s  point %d  roll %s deg", faceLabel(*model_, p.fi).c_str(), faceLabel(*model_, p.fj).c_str(), step_.point,
                    num(rollDegrees(step_.roll, std::max(1, plan_options_.rolls)), 4).c_str());
        if (report_.valid) {
          ImGui::TextColored(kGood, "valid grasp");
        } else {
          static const char* names[] = {"1 suitable pair", "2 overlap", "3 pads, no contact", "4 table"};
          for (int k = 0; k < 4; ++k)
            if (!report_.criteria[size_t(k)].passed) {
              ImGui::TextColored(kBad, "not valid: criterion %s", names[k]);
              ImGui::TextWrapped("%s", report_.criteria[size_t(k)].text.c_str());
              break;
            }
        }
      } else {
        ImGui::Text("%s", fs::path(path_).filename().c_str());
        ImGui::TextColored(kDim, "%zu faces, %s", model_->faces.size(), model_->convex ? "convex" : "concave");
      }
    });
    // Half the dual view at most: its dual points lie about the middle, where the view is fitted
    // (the hovered dual point of an edge straight below the origin lay under a full-width box).
    if (!shown_.empty()) box("##hovered", 1, 0.5f, [&] { ImGui::TextUnformatted(describeLink(*model_, shown_).c_str()); });
  }
  if (font_large_) ImGui::PopFont();
}

}  // namespace dg::viewer
