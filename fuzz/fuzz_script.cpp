// libFuzzer target: the viewer script parser and its argument readers. dg::Error is a clean
// refusal; anything else is a finding.
#include <cstdint>
#include <string>

#include "viewer/script.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const dg::viewer::ScriptCommand& c : dg::viewer::parseScript(text, "fuzz.script"))
      for (size_t i = 0; i < c.args.size(); ++i) {
        try {
          (void)dg::viewer::scriptInt(c, i);
        } catch (const dg::Error&) {
        }
        try {
          (void)dg::viewer::scriptNumber(c, i);
        } catch (const dg::Error&) {
        }
      }
  } catch (const dg::Error&) {
  }
  return 0;
}
