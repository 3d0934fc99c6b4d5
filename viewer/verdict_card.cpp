// The verdict card: a dock under the two views, always in sight while there is a current pose,
// with each criterion of §4.2 passed or failed in plain words, the offending feature as the
// labels name it, and the thesis's terms beside them (a glossary tooltip on each).
#include "viewer/viewer.h"

#include <imgui.h>

#include <algorithm>

#include "viewer/glossary.h"
#include "viewer/linking.h"

namespace dg::viewer {

namespace {

const ImVec4 kPass(0.10f, 0.55f, 0.20f, 1), kFail(0.80f, 0.12f, 0.10f, 1), kTerm(0.20f, 0.35f, 0.65f, 1);

}  // namespace

void glossaryTerm(const std::string& term) {
  ImGui::TextColored(kTerm, "%s", term.c_str());
  glossaryHover({term});
}

void glossaryHover(const std::vector<std::string>& terms) {
  if (!ImGui::IsItemHovered()) return;
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28);
  for (const std::string& term : terms) {
    const std::string t = glossaryText(term);
    if (!t.empty()) ImGui::TextUnformatted(t.c_str());
  }
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

bool Viewer::verdictShown() const { return model_ && planMatchesModel() && step_.pair >= 0; }

void Viewer::drawVerdictCard() {
  card_rect_ = {};
  if (!verdictShown() || presenter_) {  // presenter mode shows the verdict in large type instead
    card_h_ = 0;
    return;
  }
  const PairResult& p = plan_->pairs[size_t(step_.pair)];
  // Under both views, as wide as they are; its height is what its rows took last frame (the
  // views are laid out above it, Viewer::layout).
  const float x0 = views_[0].rect[0], w = views_[1].rect[0] + views_[1].rect[2] - x0;
  const float est = ImGui::GetTextLineHeightWithSpacing() * 6 + 2 * ImGui::GetStyle().WindowPadding.y;
  if (card_h_ <= 0) card_h_ = est;
  const float h = card_h_;
  // Above the lesson bar while a lesson is open.
  const float bottom = ImGui::GetIO().DisplaySize.y - (lesson_ ? lesson_bar_h_ : 0.0f);
  ImGui::SetNextWindowPos(ImVec2(x0, bottom - h), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.97f, 0.97f, 0.98f, 1));
  ImGui::Begin("##verdict", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                                         ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                         ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollbar);
  const std::string pose = "pair " + faceLabel(*model_, p.fi) + "-" + faceLabel(*model_, p.fj) +
                           (report_.have ? ", point " + std::to_string(step_.point) + ", roll " + std::to_string(int(std::lround(report_.roll_deg))) + " deg"
                                         : std::string(", no grasp point"));
  ImGui::TextColored(report_.valid ? kPass : kFail, "%s", report_.valid ? "Valid grasp" : "Not a valid grasp");
  ImGui::SameLine();
  ImGui::TextUnformatted(("- " + pose + ", FPO_" + pairSetName(p.set)).c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("(hover a blue term for its meaning)");
  if (!message_.empty()) {
    // The status line, here rather than over the dual view's legend while the card shows.
    const float tw = ImGui::CalcTextSize(message_.c_str()).x;
    ImGui::SameLine(std::max(ImGui::GetCursorPosX(), ImGui::GetWindowContentRegionMax().x - tw));
    ImGui::TextDisabled("%s", message_.c_str());
  }
  if (ImGui::BeginTable("criteria", 4, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) {
    ImGui::TableSetupColumn("verdict", ImGuiTableColumnFlags_WidthFixed, ImGui::CalcTextSize("FAIL 4").x + 4);
    ImGui::TableSetupColumn("asks", ImGuiTableColumnFlags_WidthStretch, 0.9f);
    ImGui::TableSetupColumn("found", ImGuiTableColumnFlags_WidthStretch, 1.2f);
    ImGui::TableSetupColumn("terms", ImGuiTableColumnFlags_WidthFixed, ImGui::CalcTextSize("suitable pair  FPO  G_o").x + 8);
    for (int k = 0; k < 4; ++k) {
      const CriterionResult& c = report_.criteria[size_t(k)];
      const CriterionWords words = criterionWords(k);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(c.passed ? kPass : kFail, "%s %d", c.passed ? "pass" : "FAIL", k + 1);
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", words.asks);
      ImGui::TableNextColumn();
      if (c.passed) ImGui::TextWrapped("%s", c.text.c_str());
      else {
        ImGui::PushStyleColor(ImGuiCol_Text, kFail);
        ImGui::TextWrapped("%s", c.text.c_str());
        ImGui::PopStyleColor();
      }
      ImGui::TableNextColumn();
      for (size_t t = 0; t < words.terms.size(); ++t) {
        if (t) ImGui::SameLine();
        glossaryTerm(words.terms[t]);
      }
      // Criterion 3's failing gripper part, as the thesis names it (finger_i, finger_j, palm).
      if (k == 2 && !c.passed && c.has_offense && c.offense.part != GripperPart::none) {
        ImGui::SameLine();
        glossaryTerm(gripperPartName(c.offense.part));
      }
    }
    ImGui::EndTable();
  }
  const float needed = ImGui::GetCursorPosY() + ImGui::GetStyle().WindowPadding.y - ImGui::GetStyle().ItemSpacing.y;
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  card_rect_ = {pos.x, pos.y, size.x, size.y};
  ImGui::End();
  ImGui::PopStyleColor();
  // The views give the card this height from the next frame on (layout).
  if (std::abs(needed - card_h_) > 0.5f) {
    card_h_ = needed;
    view_dirty_ = true;
    wake_frames_ = std::max(wake_frames_, 2);
  }
}

}  // namespace dg::viewer
