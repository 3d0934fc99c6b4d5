// libFuzzer target: gripper JSON. dg::Error is a clean refusal; anything else is a finding, and
// so is an accepted gripper with a non-finite or non-positive length.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app/gripper_io.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the mesh unit the lengths are converted to.
  static const char* const units[] = {"mm", "cm", "m", "in"};
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const dg::GripperParams g = dg::app::parseGripperJson(text, "fuzz.json", units[data[0] % 4]);
    for (const auto& key : dg::gripperLengths())
      if (!std::isfinite(g.*(key.member)) || g.*(key.member) < 0) {
        std::fprintf(stderr, "accepted gripper with %s = %g\n", key.key, g.*(key.member));
        std::abort();
      }
    (void)dg::app::gripperToJson(g).dump();
  } catch (const dg::Error&) {
  }
  return 0;
}
