// The streamed model document: byte for byte the tree's dump(1), and without the vertex lists.
#include <gtest/gtest.h>

#include <sstream>

#include "app/model_json.h"
#include "core/dual_model.h"

using namespace dg;

TEST(ModelJsonStream, EqualsTheTreeDump) {
  for (const char* f : {"cube.obj", "fig1-offcentre-notch.obj", "through-hole-block.obj", "fig12-comb.obj"}) {
    SCOPED_TRACE(f);
    const DualModel m = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/" + f);
    std::ostringstream out;
    app::writeModelJson(out, m);
    EXPECT_EQ(out.str(), app::modelJson(m).dump(1) + "\n");
    std::ostringstream brief;
    app::writeModelJson(brief, m, app::ModelJsonOptions{false});
    app::Json b = app::Json::parse(brief.str());
    app::Json full = app::modelJson(m);
    full.erase("vertices");
    full.erase("edges");
    EXPECT_EQ(b, full);
  }
}
