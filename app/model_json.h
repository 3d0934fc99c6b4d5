#pragma once
// The dualgrasp.model/1 JSON document (positions in the model frame, file units) and the
// human summary printed by `dualgrasp model`. Shared by the model, plan and view commands.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "core/dual_model.h"

namespace dg::app {

using Json = nlohmann::ordered_json;

Json tolerancesJson(const Tolerances& t);
Json frameJson(const ModelFrame& f);
// The input's precision (encoding, quantization, feature size), the tolerances asked for, and
// the one-line note when the precision limits the model (null otherwise).
Json precisionJson(const DualModel& m);
// Prints precisionWarning(m) as one "note: FILE: …" line on stderr when there is one.
void printPrecisionWarning(const DualModel& m);
// The whole model document. Throws dg::Error if any number is not finite (never written).
Json modelJson(const DualModel& m);

struct ModelJsonOptions {
  // false: leave out "vertices" and "edges" (the per-vertex lists; faces keep their loops of
  // vertex ids, and the document stays valid dualgrasp.model/1 apart from the two members).
  bool vertex_lists = true;
};

// Streams the document, one element at a time, never holding it whole: with vertex_lists the
// bytes equal modelJson(m).dump(1) + "\n". Throws dg::Error for a non-finite number (call
// requireFiniteModel first when `out` cannot be discarded, e.g. standard output).
void writeModelJson(std::ostream& out, const DualModel& m, const ModelJsonOptions& options = {});

// Throws dg::Error naming the model's source when a number the document holds is not finite.
void requireFiniteModel(const DualModel& m);
// A few lines: counts, signs, hull, convexity, origin shift, resting face.
std::string modelSummary(const DualModel& m);
// Throws when the document holds a NaN or an infinity anywhere.
void requireFinite(const Json& j, const std::string& what);

}  // namespace dg::app
