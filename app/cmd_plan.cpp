// `dualgrasp plan FILE [--gripper G] [--unit U] [--rolls N] [--points-per-pair K] [--pad-fraction F]
// [--frame file|model] [--pose-of pads|flange] [--pregrasp D] [--rank thesis|quality]
// [--json PATH|-] [--csv PATH|-] [--rejected] [--threads N] [--rest K] [--body K]`: the
// generate-and-test planner of chapter 7, then roll intervals and quality per valid grasp.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "app/gripper_io.h"
#include "app/limits.h"
#include "app/output.h"
#include "app/plan_json.h"
#include "core/error.h"
#include "core/planner.h"

namespace dg::app {

void addPlanCommand(CLI::App& root) {
  struct Args {
    std::string file, json, csv, frame = "file", pose_of = "pads", rank = "thesis";
    double pregrasp = 0;
    std::optional<int> rest, body;
    int rolls = 36, points = 16, threads = 0;
    double pad_fraction = 0.1;
    bool rejected = false;
    GripperChoice gripper;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand("plan", "Find valid parallel-jaw grasps (FC -> FPO -> overlap -> points -> rolls -> checks)");
  cmd->add_option("FILE", a->file, "Mesh file")->required();
  addGripperOptions(*cmd, a->gripper);
  cmd->add_option("--rolls", a->rolls, "Roll angles per grasp point, evenly over 360 degrees (roll 0: approach from above)")
      ->capture_default_str();
  cmd->add_option("--points-per-pair", a->points, "Cap on grasp points per face pair")->capture_default_str();
  cmd->add_option("--pad-fraction", a->pad_fraction, "Fraction of each pad that must lie on its face")->capture_default_str();
  cmd->add_option("--frame", a->frame, "Frame of every pose, point and direction written: file (the mesh's) or model")
      ->check(CLI::IsMember({"file", "model"}))
      ->capture_default_str();
  cmd->add_option("--pose-of", a->pose_of, "Which frame the poses place: pads (centre between the pads) or flange")
      ->check(CLI::IsMember({"pads", "flange"}))
      ->capture_default_str();
  cmd->add_option("--pregrasp", a->pregrasp, "Also give the pre-grasp pose D back along the approach (mesh units; 0: none)")
      ->capture_default_str();
  cmd->add_option("--rank", a->rank, "Grasp order: thesis ((7.1.10) pair order) or quality (combined score)")
      ->check(CLI::IsMember({"thesis", "quality"}))
      ->capture_default_str();
  cmd->add_option("--json", a->json, "Write the dualgrasp.plan/2 document to PATH (- for stdout)");
  cmd->add_option("--csv", a->csv, "Write one row per valid grasp to PATH (- for stdout)");
  cmd->add_flag("--rejected", a->rejected, "Include every rejected pose with its reason in the JSON");
  cmd->add_option("--threads", a->threads, "Worker threads (0: all cores); results do not depend on it")->capture_default_str();
  cmd->add_option("--rest", a->rest, "Face id the object rests on (default: the stable hull facet with the lowest centroid)")
      ->capture_default_str();
  cmd->add_option("--body", a->body, "Which closed body of the file to use (default: the largest)");
  cmd->footer("Example: dualgrasp plan part.stl --gripper robotiq-2f-85 --unit in --pose-of flange --pregrasp 2 --csv grasps.csv");
  cmd->callback([a] {
    const OptionLimits limits;
    requireRange("--rolls", a->rolls, 1, limits.max_rolls);
    requireRange("--points-per-pair", a->points, 1, limits.max_points_per_pair);
    requireRange("--threads", a->threads, 0, limits.max_threads);
    if (!(a->pad_fraction >= 0 && a->pad_fraction <= 1)) throw Error("--pad-fraction", "must lie in [0, 1]");
    if (!(a->pregrasp >= 0) || !std::isfinite(a->pregrasp)) throw Error("--pregrasp must be a finite distance >= 0");
    ModelOptions mo;
    mo.rest_face = idOption("--rest", a->rest);
    mo.body = idOption("--body", a->body);
    checkOutputPath(a->json);
    checkOutputPath(a->csv);
    if (!a->json.empty() && a->json == a->csv) throw Error(a->json, "given for both --json and --csv");
    DualModel model = loadDualModel(a->file, mo);
    printPrecisionWarning(model);
    std::string note;
    GripperParams gripper = resolveGripper(a->gripper, model.diagonal, &note);
    std::string source = a->gripper.gripper.empty() ? "default (scaled to the object)" : a->gripper.gripper;
    const bool quiet_stdout = a->json == "-" || a->csv == "-";
    if (!note.empty()) std::cerr << note << "\n";
    // A preset on a part drawn in another unit is the usual mistake: say so instead of
    // quietly rejecting everything.
    if (!a->gripper.gripper.empty() && (model.diagonal < 0.02 * gripper.max_opening || model.diagonal > 200 * gripper.max_opening))
      std::cerr << "note: the part's diagonal is " << model.diagonal << " " << a->gripper.unit << " against a "
                << gripper.max_opening << " " << a->gripper.unit << " opening; is --unit right?\n";
    PlannerOptions po;
    po.rolls = a->rolls;
    po.points_per_pair = a->points;
    po.threads = a->threads;
    po.keep_rejected = a->rejected;
    po.validity.pad_fraction = a->pad_fraction;
    // A progress line on a terminal once the run takes more than a second.
    const bool tty = ::isatty(2);
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    bool printed = false;
    PlanProgress progress = [&](double f) {
      if (!tty) return;
      auto now = std::chrono::steady_clock::now();
      if (now - t0 < std::chrono::seconds(1) || now - last < std::chrono::milliseconds(200)) return;
      last = now;
      printed = true;
      std::fprintf(stderr, "\rplanning: %3.0f%% of the suitable pairs", 100 * f);
      std::fflush(stderr);
    };
    PlanResult result = plan(model, gripper, po, progress);
    if (printed) std::fprintf(stderr, "\r%40s\r", "");
    GraspAnalysisOptions ao;
    ao.threads = a->threads;
    const GraspAnalysis analysis = analyzeGrasps(model, gripper, po, result, ao);
    PlanOutputOptions out;
    out.frame = parseOutputFrame(a->frame);
    out.pose_of = parsePoseOf(a->pose_of);
    out.pregrasp = a->pregrasp;
    out.rank = a->rank == "quality" ? RankBy::quality : RankBy::thesis;
    PlanReportInput in{model, gripper, source, a->gripper.unit, po, result, analysis, out};
    Json j;
    std::string csv;
    if (!a->json.empty()) j = planJson(in, a->rejected);
    if (!a->csv.empty()) csv = planCsv(in);
    if (!quiet_stdout) std::cout << planSummary(in);
    // Both files or neither.
    writeOutputs({{a->json, a->json.empty() ? std::string() : j.dump(1) + "\n", {}}, {a->csv, csv, {}}});
  });
}

}  // namespace dg::app
