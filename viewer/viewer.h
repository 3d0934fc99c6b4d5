#pragma once
// `dualgrasp view`: the interactive viewer — a GLFW window with Dear ImGui panels, the real view
// and the dual view side by side (shared rotation, zoom and pan per view), the planner in a
// background thread, the step and validity panels, and picking that links each face to its
// dual point, each vertex to its dual face and each edge to its dual edge. Files are opened on
// a background thread (ModelLoader); the previous model stays drawn until the new one is in.
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewer/lesson.h"
#include "viewer/lesson_frames.h"
#include "viewer/loader.h"
#include "viewer/planner_job.h"
#include "viewer/script.h"
#include "viewer/linking.h"
#include "viewer/origin_job.h"
#include "viewer/overlays.h"
#include "viewer/settings.h"
#include "viewer/stepping.h"
#include "core/roll_intervals.h"
#include "render/context.h"
#include "render/palette.h"
#include "render/renderer.h"

struct GLFWwindow;
struct ImFont;

namespace dg::viewer {

struct ViewerOptions {
  std::string file;    // opened at start (optional)
  std::string script;  // --script FILE: run its commands, then exit
  std::string lesson;  // --lesson FILE: open it at its first step (parsed before the window opens)
  bool presenter = false;  // --presenter: start in presenter mode (full screen, large type)
  float ui_scale = 0;      // --ui-scale, 1 to 3; 0: the settings file's
  std::string palette;     // --palette standard|high-contrast; empty: the settings file's
  std::string gripper, unit;  // override the persisted gripper choice when set
  int width = 0, height = 0;  // window size; 0: the persisted one
  // Settings file; empty: settingsPath(). `no_settings` neither reads nor writes it.
  std::string settings_file;
  bool no_settings = false;
  // What the command-line layer (app/) supplies, so the viewer reads no JSON and knows no flag:
  // the gripper for a choice (a preset name or a gripper file, in the mesh's `unit`; empty:
  // defaultGripper(diagonal), with the line to show in `note`), throwing dg::Error for a name
  // that is neither; and the lines that say why no pose is valid (the ones `plan` prints).
  // Unset: the defaults scaled to the object, and no hints.
  std::function<GripperParams(const std::string& gripper, const std::string& unit, double diagonal,
                              std::string* note)>
      resolve_gripper;
  std::function<std::vector<std::string>(const DualModel& m, const GripperParams& g,
                                         const std::string& unit, const PlanCounts& c)>
      no_grasp_hints;
  // No window (viewer/lesson_frames.h): a headless context (these backends) and frames of
  // headless_width × headless_height, the clock advanced a frame at a time by playLesson.
  bool headless = false;
  int headless_width = 0, headless_height = 0;
  std::vector<std::string> headless_backends = {"egl"};
};

// Opens the window and runs until it is closed (or the script ends). Returns the exit status:
// 0, or 1 when a script command did not meet its expectation. Throws dg::Error when no window
// can be opened or the script does not parse.
int runViewer(const ViewerOptions& options);

// The bundled models (assets/ beside the source tree or installed): the polyhedra (.obj), then
// the polygons of the 2-D mode (.poly).
std::vector<std::string> bundledModels();

class Viewer {
public:
  explicit Viewer(const ViewerOptions& options);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;
  int run();

  // GLFW callbacks (forwarded through the window's user pointer).
  void onScroll(double dy);
  void onDrop(const std::string& path);
  void onEvent() { ++events_; }  // any input or window event: draw the next frames
  // A key event from GLFW's callback: presses (and auto-repeats) are queued for handleKeys, so
  // a tap whose press and release both arrive before the next frame still counts.
  void onKey(int key, int action, int mods);
  // A press and release of the key `name` (right, left, up, down, n, [, ], pagedown, pageup,
  // shift+right, shift+left) delivered before the next frame, as a tap shorter than a frame
  // arrives (script `tap`); false for another name.
  bool tapKey(const std::string& name);
  // Moves the dualization origin to `origin_in_file` (file frame, file units; nullopt: the
  // volume centroid, moved off a face plane when one passes through it) without rebuilding the
  // model: faces, loops, edges and the hull stay, offsets, dual points and signs follow (§3.2,
  // core/dualization_origin.h); the plan is dropped (its FPO sets used the old signs). False,
  // with the reason in `why` (in the mesh unit), when a face plane passes within the clearance;
  // the previous origin then stays. The origin panel, the script and lesson command `origin`
  // and the lesson transitions all go through it.
  bool setDualizationOrigin(std::optional<Vec3> origin_in_file, std::string* why);
  // Headless only (lesson_frames.cpp): plays the open lesson's steps in order at `fps`, handing
  // each frame to `sink` (viewer/lesson_frames.h).
  void playLessonFrames(double fps, double hold_s, const LessonFrameSink& sink);

private:
  void installCallbacks();  // the window's input and event callbacks (viewer.cpp)
  // ---- model, gripper, planner (viewer.cpp)
  // Starts loading `path` in the background (superseding a pending load); pollLoad swaps the
  // model in when it is done, or shows the error and keeps the previous model.
  void openFile(const std::string& path, int body = -1);
  void pollLoad();
  void cancelLoad();
  bool rebuildModel(const ModelOptions& mo, std::string* why = nullptr);
  void setModel(std::shared_ptr<const DualModel> m);
  // A new model, or the same one dualized about another origin: the plan, the step, the roll
  // sweep and the tables' sorted rows were for the old one and go (a running planner is cancelled).
  void dropPlanAndTables();
  // ---- the dualization origin (origin.cpp)
  // Like setDualizationOrigin, but on the worker for large models (a drag: the latest wins).
  void requestOrigin(std::optional<Vec3> origin_in_file);
  // The origin as the current mode allows it: in the 2-D mode moved into the polygon's plane.
  std::optional<Vec3> inPlane(std::optional<Vec3> origin_in_file) const;
  // `mode 2d|3d` (script, lesson, Display panel): false with the reason when the model is no
  // polygon (the 2-D mode needs a polygon file, core/polygon.h).
  bool setPlaneMode(bool plane, std::string* why);
  void pollOrigin();                    // swaps in the worker's latest outcome
  void applyOrigin(OriginOutcome out);  // the swap (or the refusal's line)
  // FPO counts of the shown model, computed once per change. On a large model whose origin was
  // dragged the last counts stay (pairCountsFresh false) while the worker counts, asked for once
  // no origin step waits (the drag rests or ended); `now`: computed here if not fresh.
  const PairSetCounts* pairCounts(bool now = false);
  bool pairCountsFresh() const;
  std::optional<std::array<double, 2>> originOnScreen() const;  // window coordinates, in the real view
  bool nearOriginHandle(double x, double y) const;
  void startOriginDrag(double x, double y);
  Vec3 originDragTarget(double x, double y, bool axis) const;  // file frame
  void dragOrigin(double x, double y, bool axis);
  void drawOriginHandle();
  void resolveGripperChoice();
  void startPlanner();
  void pollPlanner();
  bool planMatchesModel() const;
  void setStep(const StepState& s);
  // Sets the pair filter and moves the step to the first pair it admits (viewer/stepping.h).
  void setPairFilter(const PairFilter& f);
  void updatePose();
  void rebuildScenes();
  void applyHighlight(const std::vector<Link>& links);
  void recolourFaces(const std::vector<int>& faces, bool lit);
  render::Camera camera(int view) const;
  void fit();
  void setView(double azimuth_deg, double elevation_deg);  // a turntable view, in the current mode
  void setRotationMode(render::RotationMode mode);
  // A left drag of `view` from (x0, y0) to (x1, y1), window coordinates.
  void orbitDrag(int view, double x0, double y0, double x1, double y1);
  // ---- input and frame (viewer.cpp)
  void layout(int win_w, int win_h);
  int viewAt(double x, double y) const;  // 0 real, 1 dual, -1 neither
  render::Viewport viewport(int view) const;  // framebuffer pixels, origin top left
  // The views' rects: their areas less the legend's strip when the legend goes in a margin
  // (render::geometryViewport, sized for the legend with its "highlighted" entry, so that a
  // hover never moves the view).
  void applyLegendStrips();
  render::FrameOptions frameOptions() const;  // size, samples, text scale, legend, background
  std::uint32_t pickId(double x, double y);   // render id under the cursor (window coordinates)
  void handleMouse();
  void handleKeys();
  void onKeyPress(int key, bool repeat, int mods);  // one key press (or auto-repeat) outside a text field
  std::vector<double> viewKey() const;
  void renderFrame();
  // One frame after the platform backend's NewFrame: the panels laid out and built, the pose,
  // scenes and highlight brought up to date, and (when `draw`) the views and panels rendered.
  // The window's loop and the headless player both go through it.
  void composeFrame(int win_w, int win_h, bool draw);
  double clockSeconds() const;  // glfwGetTime, or the headless clock (frames / fps)
  const render::Image& headlessFrame();  // three passes (auto-sized panels settle), the last drawn
  void takeScreenshot(const std::string& path);
  void benchStep();
  void benchFinish();
  // ---- panels (panels.cpp)
  void drawUi();
  void drawMenu();
  void panelModel();
  void panelTables();
  void panelPlaneTables();  // the 2-D mode's edge and vertex tables
  void panelDisplay();
  void panelGripper();
  void panelPlanner();
  void panelPairs();
  void panelStep();
  void panelPairFilter();
  void panelValidity();
  void panelOrigin();
  void drawRollDiagram();
  void drawHelp();
  void drawViewOverlays();
  // The verdict card (verdict_card.cpp): a dock under both views for the current pose, each
  // criterion passed or failed in plain words beside its thesis terms (glossary tooltips).
  bool verdictShown() const;
  void drawVerdictCard();
  // ---- script (script_run.cpp)
  void scriptStep();
  void runCommand(const ScriptCommand& c);
  // ---- lessons (lesson_run.cpp, docs/LESSONS.md)
  // Everything a lesson step can set, kept per step so that showing step k again — forward or
  // back — gives exactly the state (and the frame) its first showing gave.
  struct LessonState {
    std::string path, title;
    std::shared_ptr<const LoadedMesh> mesh;
    ModelOptions model_options;
    std::shared_ptr<const DualModel> model;
    std::optional<PlanResult> plan;
    std::shared_ptr<const DualModel> plan_model;
    GripperParams plan_gripper;
    PlannerOptions plan_options;
    double plan_seconds = 0;
    std::string plan_error;
    StepState step;
    PairFilter filter;
    DisplayToggles display;
    render::Rotation rotation;
    std::array<double, 2> zoom{1, 1};
    std::array<Vec3, 2> target{Vec3::Zero(), Vec3::Zero()};
    std::optional<Link> hover;
    Link selected;
    std::string message, error;
  };
  void openLesson(Lesson lesson);        // starts at step 1 (the state before it: baseLessonState)
  void closeLesson();                    // the display toggles and rotation mode before it return
  void lessonGo(int step);               // asks for step `step` (0-based, clamped)
  void lessonPump();                     // each loop turn: runs a step's commands, the transition
  bool lessonBusy() const;               // a step runs, a transition plays, or one is asked for
  LessonState captureLessonState() const;
  void restoreLessonState(const LessonState& s);
  void lessonError(int line, const std::string& problem);
  void startTransition(const LessonState& from, int step);
  void transitionFrame();                // interpolates camera, origin and roll (§ docs/LESSONS.md)
  void drawLessonBar();                  // panels.cpp: title, step k / n, caption, buttons
  // ---- presenter mode (viewer.cpp, panels.cpp): full screen on the primary monitor, the
  // sidebar and menu bar hidden, the caption, the verdict and the hovered feature in large type.
  void setPresenter(bool on);
  void drawPresenterOverlays();
  void setScheme(render::palette::Scheme scheme);  // the scenes' palette (render/palette.h)

  ViewerOptions options_;
  std::string settings_path_;
  ViewerSettings settings_;

  std::unique_ptr<render::Context> context_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<render::Renderer> renderer_;
  bool imgui_ready_ = false;
  float ui_scale_ = 1;

  // The model: the prepared mesh is kept so a new origin or resting face rebuilds quickly.
  std::string path_;
  std::shared_ptr<const LoadedMesh> mesh_;
  ModelOptions model_options_;
  std::shared_ptr<const DualModel> model_;
  std::string error_;    // shown in the window until dismissed or the next success
  std::string message_;  // last informational line
  std::string open_buffer_;

  // Gripper and planner.
  GripperParams gripper_;
  std::string gripper_note_;
  std::string gripper_file_buffer_;
  PlannerOptions planner_options_;
  PlannerJob job_;
  std::optional<PlanResult> plan_;
  std::shared_ptr<const DualModel> plan_model_;
  GripperParams plan_gripper_;
  PlannerOptions plan_options_;
  std::unique_ptr<PoseChecker> checker_;
  std::string plan_error_;
  double plan_seconds_ = 0;
  bool plan_stale_ = false;  // gripper or options changed since the run

  StepState step_;
  PairFilter pair_filter_;  // the pairs the step controls move through
  char filter_face_text_[32] = "";
  PoseReport report_;
  std::vector<PoseVerdict> sweep_;
  std::vector<RollInterval> sweep_intervals_;  // maximal valid-roll intervals of the sweep
  std::array<int, 2> sweep_key_{-2, -2};
  bool pose_dirty_ = true;
  bool playing_ = false;
  double play_clock_ = 0;

  // The dualization origin: every move starts from the model as built (so rounding does not
  // add up over a drag); small models are re-dualized on the UI thread, larger ones on the worker.
  static constexpr size_t kOriginSyncFaces = 5000;
  static constexpr float kHandleRadius = 9;  // the handle's ring, window pixels at scale 1
  std::shared_ptr<const DualModel> origin_base_;
  OriginJob origin_job_;
  long long origin_serial_ = 0, origin_applied_serial_ = 0, origin_updates_ = 0;
  double origin_last_ms_ = 0;           // the last re-dualization (with scenes when on the worker)
  std::string origin_message_;          // the last refusal, in the mesh unit
  std::optional<PairSetCounts> pair_counts_;
  // Models are told apart by generation, not address: the origin worker moves a model no one
  // holds on to another origin in place (origin_job.h).
  long long model_gen_ = 0;             // incremented whenever model_ changes
  long long pair_counts_gen_ = -1, counts_asked_gen_ = -1;
  std::vector<double> pair_counts_gripper_;
  struct OriginDrag {
    std::array<double, 2> press{};      // window coordinates
    Vec3 start_file = Vec3::Zero();     // the origin at the press
    Vec3 right = Vec3::UnitX(), up = Vec3::UnitY();  // the screen's axes in the file frame
    double per_px = 0;                  // file units per pixel at the origin's depth
    Vec3 last = Vec3::Constant(std::nan(""));
  };
  std::optional<OriginDrag> origin_drag_;
  // A large model's copies for the drag are asked of the worker once the handle is hovered or
  // pressed (OriginJob::prepare); once per model as built.
  bool origin_prepared_ = false;
  void prepareOriginDrag();
  // While the origin is dragged on a large model the real view keeps its scene, buffers and
  // pixels (its geometry only translates with the model frame) and only the dual scene is
  // swapped in: the real scene stays in the model frame it was built in, where the current
  // model frame's origin sits at real_offset_ (views_[0].target is in that frame too). Its
  // origin-dependent marks (axes, table) are rebuilt once the drag is released and the worker idle.
  bool real_kept_ = false;
  Vec3 real_offset_ = Vec3::Zero();
  bool dual_only_ = false;       // the next rebuildScenes rebuilds only the dual scene
  bool dual_dirty_ = false;      // only the dual view changed since the last render
  std::shared_ptr<render::Scene> prebuilt_dual_;  // from the worker, for prebuilt_dual_model_
  std::shared_ptr<const DualModel> prebuilt_dual_model_;
  DisplayToggles prebuilt_dual_toggles_;
  void rebuildDualScene();       // the dual-only rebuild (and its highlight)
  std::array<float, 3> origin_field_{};  // the panel's x, y, z while typed (Enter commits)

  float card_h_ = 0;                    // the verdict card's height (window coordinates)
  std::array<float, 4> card_rect_{};    // x, y, w, h as drawn last frame

  // Linking.
  Link view_hover_, table_hover_, selected_;
  std::optional<Link> forced_hover_;
  Link shown_;  // the hover shown now (forced, table row or view)

  // The background load and what the last one gave (scripts: `open`, `wait-load`).
  ModelLoader loader_;
  struct LoadReport {
    bool have = false;
    std::string path, error;  // error empty: loaded
    double seconds = 0;
    long long frames = 0;     // frames drawn while it loaded
  };
  LoadReport last_load_;
  // The first scenes of a loaded model, built on the loader's thread (used when the toggles
  // still match; the GPU upload happens in rebuildScenes).
  std::shared_ptr<std::array<render::Scene, 2>> prebuilt_;
  std::shared_ptr<const DualModel> prebuilt_model_;
  DisplayToggles prebuilt_toggles_;
  long long load_frames_at_start_ = 0;

  // One view's own state (libigl's ViewerCore, apart from the model's data above): its camera
  // (zoom and pan; the rotation is shared), where it sits in the window, and its scenes on the
  // CPU and the GPU. A scene is built without the hover/selection highlight, which lives in
  // lit_scene (a few features drawn on top) and in the real view's face colours, patched on the
  // GPU in place. views_[0] is the real view, views_[1] the dual view.
  struct View {
    double zoom = 1;
    Vec3 target = Vec3::Zero();       // what the camera turns about (pan)
    std::array<float, 4> rect{};      // x, y, w, h, window coordinates: where the geometry goes
    std::array<float, 4> area{};      // the view's whole area: rect and the legend's strip
    float strip = 0;                  // legend-margin: the strip right of rect (window pixels)
    double radius = 1;                // camera radius, fixed per model and toggles
    render::Scene scene;
    std::unique_ptr<render::GpuScene> gpu;
    render::Scene lit_scene;
    std::unique_ptr<render::GpuScene> lit_gpu;
    size_t legend_size = 0;           // scene.legend before the "highlighted" entry
  };
  std::array<View, 2> views_;
  render::Rotation rotation_;  // shared by both views
  int drag_view_ = -1, drag_button_ = -1;
  bool dragging_split_ = false;
  double last_x_ = 0, last_y_ = 0, press_x_ = 0, press_y_ = 0;

  render::Overlay base_overlay_;          // what the views' scenes were built with
  std::vector<FaceRun> face_runs_;        // views_[0].scene's face triangles
  std::vector<Link> lit_links_;           // the highlight drawn now
  std::vector<int> lit_faces_;            // faces recoloured in views_[0].gpu
  bool scenes_dirty_ = true;
  // Redraw only on change: the views are rendered again only when their key (camera, layout,
  // samples) or their content changed; otherwise the last frame is presented with new panels.
  bool view_dirty_ = true;
  bool ui_in_resolved_ = false;  // the last render drew the panels into it (screenshots)
  std::vector<double> last_key_;
  long long events_ = 0, events_seen_ = 0;
  struct KeyPress {
    int key = 0;
    bool repeat = false;  // an auto-repeat of a held key
    int mods = 0;         // GLFW_MOD_* held with it
  };
  std::vector<KeyPress> key_presses_;  // since the last frame, in order (onKey)
  int wake_frames_ = 0;          // frames still to draw after the last event
  std::string gl_renderer_;
  bool software_gl_ = false;     // llvmpipe and the like (softwareRenderer)
  int samples_ = 1;              // MSAA of the views (settings_.msaa, or chosen for the renderer)
  long long renders_ = 0;        // frames that rendered the views (not only the panels)
  long long scene_gen_ = 0;      // counts rebuildScenes
  bool labels_need_ids_ = false; // a scene has anchored labels: every render runs the ID pass
  bool ids_solid_only_ = false;  // frame_.ids came from the colour pass (no translucent ids)
  std::vector<double> ids_key_;  // view key + scene_gen_ of frame_.ids; empty when stale
  std::vector<double> pick_key_; // the same plus the cursor pixel of the last pick
  std::unique_ptr<render::Renderer> pick_renderer_;  // its own 1×1 targets (one-pixel ID pass)
  long long picks_ = 0;
  bool pick_pending_ = false;    // a pick deferred until the cursor rests
  double cursor_moved_at_ = 0;   // glfwGetTime of the last cursor step over a view
  double last_render_ms_ = 0;    // the last render of the views, finished
  static constexpr double kPickRest = 0.08;     // s the cursor rests before a slow pick
  static constexpr double kSlowRenderMs = 60;   // renders slower than this defer picking
  double pick_ms_ = 0;           // total time in pickId's one-pixel renders
  bool radius_valid_ = false;  // views_[v].radius is set for the model and toggles
  bool focus_open_ = false;
  std::string script_failure_;  // a failure found after its command ran (screenshot write)
  int planner_line_ = -1;       // script command waiting on the planner
  bool planner_expect_fail_ = false;
  render::Frame frame_;

  // Layout, window coordinates; framebuffer pixels = window × fb_scale_.
  float menu_h_ = 0;
  float panel_w_ = 400;
  float split_x_ = 0;
  double fb_scale_ = 1;
  int fb_w_ = 0, fb_h_ = 0;

  // The tables' row order, sorted again only when the model or the sort column changes (a
  // million faces would otherwise be sorted every frame).
  struct TableOrder {
    const DualModel* model = nullptr;
    int column = -2;
    bool ascending = true;
    std::vector<int> rows;
  };
  TableOrder face_order_, vertex_order_;
  const DualModel* signs_model_ = nullptr;
  int plus_signs_ = 0;

  bool show_help_ = false;
  std::string screenshot_path_, ids_path_;
  std::string title_ = "DualGrasp viewer";  // the window title: the open file's name first
  int screenshot_wait_ = 0;
  double frame_ms_ = 0;  // smoothed work time of a drawn frame
  long long frames_ = 0;

  // `bench-frames N MODE`: N frames, each forcing one kind of change, timed to the swap.
  struct Bench {
    std::string mode;  // orbit, hover, pick, ui, origin (the origin's handle dragged in a circle)
    int frames = 0, warmup = 3, done = 0, line = 0;
    std::vector<double> ms;
    long long renders_at_start = 0, picks_at_start = 0;
    double pick_ms_at_start = 0;
    bool planner_at_start = false, planner_stopped = false;
    long long origin_updates_at_start = 0;  // `origin`: re-dualizations swapped in (or refused)
    double origin_ms = 0;                   // their work, summed
    double origin_scene_ms = 0, origin_counts_ms = 0;  // of which the dual scene, the FPO counts
    // `profile`: each rendered frame's passes finished one by one (glFinish, so the frames are
    // slower), their wall times summed by pass over the timed frames and printed at the end.
    bool profile = false;
    std::vector<std::pair<std::string, double>> pass_ms;
    void addPass(const std::string& pass, double ms);
  };
  std::optional<Bench> bench_;
  std::optional<std::array<double, 2>> bench_cursor_;  // `pick`: the cursor, window coordinates

  // Script.
  std::vector<ScriptCommand> script_;
  size_t script_pos_ = 0;
  int wait_frames_ = 0;
  bool wait_planner_ = false;
  bool wait_origin_ = false;  // `wait-origin`
  bool wait_load_ = false;       // the script waits for the pending load
  bool load_report_ = false;     // `wait-load`: print the load's line on stdout
  bool load_may_fail_ = false;   // the FILE given beside --script: a failure only shows
  int load_line_ = -1;
  bool load_expect_fail_ = false;
  int exit_code_ = 0;
  bool quit_ = false;

  // Lesson.
  std::optional<Lesson> lesson_;
  int lesson_step_ = -1;    // the step shown (0-based); -1 until the first has run
  int lesson_target_ = -1;  // the step asked for
  std::vector<LessonState> lesson_states_;  // the state after step k, for the steps run so far
  LessonState lesson_base_;                 // the state before step 1
  struct LessonRun {
    int step = 0;
    size_t next = 0;        // its next command
    int waiting_line = 0;   // the `open` / `run-planner` line being waited for
    bool animate = false;   // transition from `from` when done
    LessonState from;
  };
  std::optional<LessonRun> lesson_run_;
  struct Transition {
    int step = 0;
    double start = 0, seconds = 0;  // glfwGetTime
    render::Rotation rotation;
    std::array<double, 2> zoom{1, 1};
    std::array<Vec3, 2> target{Vec3::Zero(), Vec3::Zero()};
    std::optional<Vec3> from_origin;             // file frame; set when the origin moves on one mesh
    int from_roll = -1;                          // set when only the roll changes
  };
  std::optional<Transition> transition_;
  DisplayToggles lesson_saved_display_;
  render::RotationMode lesson_saved_mode_ = render::RotationMode::turntable;
  // The caption as laid out in the last frame, window coordinates (script `print-lesson`).
  std::array<float, 4> caption_box_{}, caption_text_{};
  float lesson_bar_h_ = 0;  // the lesson bar's height in the last frame (the views end above it)

  // Headless (lesson_frames.cpp): no window; frames of this size, the clock in frames.
  bool headless_ = false;
  int headless_w_ = 0, headless_h_ = 0;
  long long clock_frames_ = 0;
  double clock_fps_ = 10;

  // Presenter mode.
  bool presenter_ = false;
  std::array<int, 4> windowed_{};  // the window's x, y, width, height before full screen
  ImFont* font_large_ = nullptr;   // the presenter's type: 2.4 × the panels' size
};

}  // namespace dg::viewer
