#pragma once
// The thesis's terms as the viewer uses them, each with a plain meaning and the section that
// defines it: the tooltips of the verdict card and the panels read them from here, so a term
// is explained the same way wherever it appears.
#include <string>
#include <vector>

namespace dg::viewer {

struct GlossaryEntry {
  const char* term;     // as the UI writes it: "FPO_ch", "G_o", "finger_i", …
  const char* meaning;  // one or two plain sentences
  const char* section;  // "§7.1.2", "(7.1.10)", …
};

const std::vector<GlossaryEntry>& glossary();
// The entry for `term`, nullptr when the glossary has none.
const GlossaryEntry* glossaryEntry(const std::string& term);
// "TERM (SECTION): MEANING", the tooltip's text; empty for an unknown term.
std::string glossaryText(const std::string& term);

// The verdict card's line for criterion k (0..3) of §4.2: what it asks in plain words and the
// thesis terms beside it (each in the glossary).
struct CriterionWords {
  const char* asks;                // "the two faces are parallel, face away and fit the opening"
  std::vector<std::string> terms;  // {"suitable pair", "FPO"}
};
CriterionWords criterionWords(int k);

// ImGui (viewer/verdict_card.cpp): `term` in the glossary's colour with its tooltip on hover;
// the tooltip alone, one line per term, for the last item drawn (a panel's line or a header
// naming the terms).
void glossaryTerm(const std::string& term);
void glossaryHover(const std::vector<std::string>& terms);

}  // namespace dg::viewer
