#include "viewer/glossary.h"

namespace dg::viewer {

const std::vector<GlossaryEntry>& glossary() {
  static const std::vector<GlossaryEntry> g = {
      {"dual point", "The point n/d standing for a face plane n.x = d: its direction is the normal, its length 1/distance.",
       "\xc2\xa7" "3.1.1"},
      {"sign", "+ when the face's outward normal points away from the dualization origin, - when it points toward it.",
       "\xc2\xa7" "3.1.1"},
      {"dualization origin", "The point the dual is taken about (the volume centroid unless moved); a plane through it has "
                             "no dual point.", "\xc2\xa7" "3.2"},
      {"criterion", "One of the four conditions of a valid grasp: suitable faces, overlap, pads only, clear of the table.",
       "\xc2\xa7" "4.2"},
      {"suitable pair", "Two faces that are parallel, face away from each other and are closer than the gripper's opening.",
       "\xc2\xa7" "4.2 (1), \xc2\xa7" "5.2, \xc2\xa7" "6.1"},
      {"FC", "Every pair of distinct faces: the candidates criterion 1 is tested on.", "(7.1.1)"},
      {"FPO", "The pairs of FC that pass criterion 1 (parallel, opposite, within the opening).", "\xc2\xa7" "7.1.1"},
      {"FPO_ch", "Suitable pairs with both faces on the convex hull: searched first, interference is simplest there.",
       "(7.1.6), \xc2\xa7" "7.1.2"},
      {"FPO_d", "Suitable pairs whose planes lie on either side of the origin (s < 0): little torque on the gripper.",
       "\xc2\xa7" "7.1.2"},
      {"FPO_s", "Suitable pairs whose planes lie on the same side of the origin (s > 0): searched last.", "(7.1.7)"},
      {"rank", "The priority inside a set: |sgn_i/|f'_i| - sgn_j/|f'_j||, small when the pair is centred on the origin.",
       "(7.1.10)"},
      {"overlap polygon", "One face's outline projected onto the other's plane, intersected with it: the grasp points lie "
                          "in it.", "\xc2\xa7" "4.2 (2), \xc2\xa7" "5.3"},
      {"pad", "The gripping surface at a fingertip; it must lie on its face by at least the pad fraction.",
       "\xc2\xa7" "4.2 (3), \xc2\xa7" "5.4"},
      {"G_i", "The gripper's inside model: its pads and palm face, sized by the finger separation; it checks pad contact "
              "and palm clearance.", "\xc2\xa7" "4.1"},
      {"G_o", "The gripper's outside model: its outer surfaces (fingers, palm), the same at every opening; it checks "
              "collisions with the object.", "\xc2\xa7" "4.1"},
      {"palm", "The gripper's body between the fingers' roots; its plane's dual point tests it against the object.",
       "\xc2\xa7" "4.1, \xc2\xa7" "5.5.1"},
      {"finger_i", "The finger on face f_i, the first face of the pair (the grasp axis runs from f_i to f_j).",
       "\xc2\xa7" "4.1, \xc2\xa7" "6.9"},
      {"finger_j", "The finger on face f_j, the second face of the pair.", "\xc2\xa7" "4.1, \xc2\xa7" "6.9"},
      {"T'", "The table plane's dual point, on the -v axis; a gripper corner whose dual plane its position vector crosses "
             "lies below the table.", "\xc2\xa7" "5.5.2"},
      {"hull", "The convex hull of the object; its facets' dual points bound the polar of the hull.", "\xc2\xa7" "5.6"},
  };
  return g;
}

const GlossaryEntry* glossaryEntry(const std::string& term) {
  for (const GlossaryEntry& e : glossary())
    if (term == e.term) return &e;
  return nullptr;
}

std::string glossaryText(const std::string& term) {
  const GlossaryEntry* e = glossaryEntry(term);
  return e ? std::string(e->term) + " (" + e->section + "): " + e->meaning : std::string();
}

CriterionWords criterionWords(int k) {
  switch (k) {
    case 0: return {"the two faces are parallel, face away from each other and fit the opening", {"suitable pair", "FPO"}};
    case 1: return {"the faces overlap when one is projected onto the other", {"overlap polygon"}};
    case 2: return {"the pads lie on the two faces and nothing else touches", {"pad", "G_i", "G_o"}};
    default: return {"the gripper stays above the table", {"T'"}};
  }
}

}  // namespace dg::viewer
