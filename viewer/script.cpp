#include "viewer/script.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/dual_model.h"
#include "core/error.h"
#include "core/feature_names.h"
#include "core/input_file.h"

namespace dg::viewer {

namespace {

struct Arity {
  int min, max;
  bool rest_of_line;  // one argument: everything after the verb
};

const std::map<std::string, Arity>& verbs() {
  static const std::map<std::string, Arity> v = {
      {"open", {1, 1, true}},          {"pair", {1, 1, false}},        {"next-pair", {0, 0, false}},
      {"prev-pair", {0, 0, false}},    {"point", {1, 1, false}},       {"next-point", {0, 0, false}},
      {"roll", {1, 1, false}},         {"next-roll", {0, 0, false}},   {"hover", {1, 2, false}},
      {"toggle", {1, 2, false}},       {"run-planner", {0, 0, false}}, {"cancel-planner", {0, 0, false}},
      {"wait-frames", {1, 1, false}},  {"screenshot", {1, 1, true}},   {"screenshot-ids", {1, 1, true}},
      {"camera", {2, 2, false}},       {"fit", {0, 0, false}},         {"expect-error", {1, 1, true}},
      {"expect-no-error", {0, 0, false}}, {"expect-faces", {1, 1, false}}, {"expect-valid", {0, 0, false}},
      {"quit", {0, 0, false}},         {"start-planner", {0, 0, false}}, {"wait-planner", {0, 0, false}},
      {"bench-frames", {2, 3, false}}, {"msaa", {1, 1, false}},
      {"open-async", {1, 1, true}},    {"wait-load", {0, 0, false}},   {"cancel-load", {0, 0, false}},
      {"expect-loading", {0, 0, false}}, {"orbit", {2, 2, false}},    {"rotation-mode", {1, 1, false}},
      {"expect-rotation-mode", {1, 1, false}}, {"filter", {1, 2, false}}, {"print-step", {0, 0, false}},
      {"expect-title", {1, 1, true}}, {"tap", {1, 1, false}},
      {"lesson", {1, 1, true}},        {"lesson-next", {0, 0, false}}, {"lesson-prev", {0, 0, false}},
      {"lesson-step", {1, 1, false}},  {"expect-lesson-step", {1, 1, false}}, {"print-lesson", {0, 0, false}},
      {"close-lesson", {0, 0, false}}, {"origin", {1, 3, false}}, {"zoom", {2, 2, false}},
      {"presenter", {1, 1, false}},    {"palette", {1, 1, false}},
      {"drag-origin", {2, 4, false}}, {"wait-origin", {0, 0, false}}, {"expect-sign", {2, 2, false}},
      {"print-origin", {0, 0, false}}, {"print-layout", {0, 0, false}},
      {"mode", {1, 1, false}},         {"hover-at", {1, 2, false}},    {"print-hover", {0, 0, false}},
  };
  return v;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

}  // namespace

std::vector<ScriptCommand> parseScript(const std::string& text, const std::string& source) {
  std::vector<ScriptCommand> out;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    std::string s = trim(raw);
    if (s.empty() || s[0] == '#') continue;
    ScriptCommand c;
    c.line = line;
    c.text = s;
    if (s[0] == '!') {
      c.expect_fail = true;
      s = trim(s.substr(1));
    }
    const size_t sp = s.find_first_of(" \t");
    c.verb = s.substr(0, sp);
    const std::string rest = sp == std::string::npos ? "" : trim(s.substr(sp));
    auto it = verbs().find(c.verb);
    if (it == verbs().end()) {
      std::string known;
      for (const auto& [k, a] : verbs()) known += (known.empty() ? "" : ", ") + k;
      throw Error(source, "line " + std::to_string(line) + ": unknown command '" + c.verb + "' (known: " + known + ")");
    }
    if (it->second.rest_of_line) {
      if (!rest.empty()) c.args.push_back(rest);
    } else {
      std::istringstream words(rest);
      std::string w;
      while (words >> w) c.args.push_back(w);
    }
    const int n = int(c.args.size());
    if (n < it->second.min || n > it->second.max)
      throw Error(source, "line " + std::to_string(line) + ": '" + c.verb + "' takes " +
                              (it->second.min == it->second.max ? std::to_string(it->second.min)
                                                                : std::to_string(it->second.min) + "-" + std::to_string(it->second.max)) +
                              " argument(s), got " + std::to_string(n));
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<ScriptCommand> readScript(const std::string& path) {
  return parseScript(readRegularFile(path, kMaxScriptBytes, "script"), path);
}

int scriptInt(const ScriptCommand& c, size_t arg) {
  const std::string& s = c.args.at(arg);
  try {
    size_t used = 0;
    const int v = std::stoi(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw Error("line " + std::to_string(c.line), "'" + c.verb + "': expected an integer, got '" + s + "'");
}

int scriptFeature(const ScriptCommand& c, const std::string& kind, size_t arg, const DualModel& m) {
  const std::string& s = c.args.at(arg);
  int k = kind == "face" ? findFace(m, s) : kind == "vertex" ? findVertex(m, s) : -1;
  if (kind == "edge")  // by its two faces as the labels name it ("F/G", either order), e.g. a polygon's vertex
    for (int e = 0; e < int(m.edges.size()) && k < 0; ++e) {
      const std::string label = edgeLabel(m, e);
      const size_t slash = label.find('/');
      if (label == s || (slash != std::string::npos && label.substr(slash + 1) + "/" + label.substr(0, slash) == s)) k = e;
    }
  return k >= 0 ? k : scriptInt(c, arg);  // an id; out-of-range ids are refused by the caller
}

double scriptNumber(const ScriptCommand& c, size_t arg) {
  const std::string& s = c.args.at(arg);
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw Error("line " + std::to_string(c.line), "'" + c.verb + "': expected a number, got '" + s + "'");
}

}  // namespace dg::viewer
