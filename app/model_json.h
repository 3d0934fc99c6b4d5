#pragma once
// The dualgrasp.model/1 JSON document (positions in the model frame, file units) and the
// human summary printed by `dualgrasp model`. Shared by the model, plan and view commands.
#include <nlohmann/json.hpp>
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
// A few lines: counts, signs, hull, convexity, origin shift, resting face.
std::string modelSummary(const DualModel& m);
// Throws when the document holds a NaN or an infinity anywhere.
void requireFinite(const Json& j, const std::string& what);

}  // namespace dg::app
