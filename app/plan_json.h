#pragma once
// The dualgrasp.plan/2 JSON document, the grasp CSV and the human summary of `dualgrasp plan`.
// One frame per document (file by default, `--frame model`), stated in the document; every
// pose follows the convention of core/pose_convention.h (README, "Pose convention").
// Shared with the viewer (the no-grasp hints).
#include <string>
#include <vector>

#include "app/model_json.h"
#include "core/grasp_quality.h"
#include "core/planner.h"
#include "core/pose_convention.h"

namespace dg::app {

enum class RankBy { thesis, quality };  // (7.1.10) order, or qualityScore (core/grasp_quality.h)
const char* rankByName(RankBy r);

// What the documents are written in and of.
struct PlanOutputOptions {
  OutputFrame frame = OutputFrame::file;
  PoseOf pose_of = PoseOf::pads;
  double pregrasp = 0;         // stand-off along −approach for the pre-grasp pose; 0: none
  RankBy rank = RankBy::thesis;
};

struct PlanReportInput {
  const DualModel& model;
  const GripperParams& gripper;
  std::string gripper_source;  // "preset", "file PATH" or "default (scaled to the object)"
  std::string unit;            // the mesh's unit as given (mm unless --unit)
  const PlannerOptions& options;
  const PlanResult& result;
  const GraspAnalysis& analysis;  // roll intervals and quality (analyzeGrasps)
  PlanOutputOptions output;
};

// The order grasps are reported in: indices into result.grasps.
std::vector<int> reportOrder(const PlanReportInput& in);

Json planJson(const PlanReportInput& in, bool with_rejected);
std::string planCsv(const PlanReportInput& in);
std::string planSummary(const PlanReportInput& in, int best = 5);
// `m2o`: model frame → the document's frame (points of the offense are converted).
Json offenseJson(const DualModel& m, const Offense& o, const Mat4& m2o = Mat4::Identity());

// One line per dominant reason why no pose is valid, from the counts and the part's size (e.g.
// "all 12 suitable pairs are wider than the 85 mm opening: is the mesh in inches? try --unit
// in"). Empty when some pose is valid. `unit`: the mesh's unit as given.
std::vector<std::string> noGraspHints(const DualModel& m, const GripperParams& g, const std::string& unit,
                                      const PlanCounts& c);

// "60 x 30 x 40 mm, from (-30, -15, -20) to (30, 15, 20)": the bounding box in the file frame.
std::string sizeLine(const DualModel& m, const std::string& unit);

}  // namespace dg::app
