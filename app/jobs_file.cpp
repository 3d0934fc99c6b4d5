#include "app/jobs_file.h"

#include <nlohmann/json.hpp>

#include <sstream>

#include "core/error.h"
#include "core/input_file.h"

namespace dg::app {

namespace {

using nlohmann::json;

std::string typeError(const std::string& key, const char* expected) {
  return "'" + key + "' must be " + expected;
}

std::string text(const json& v, const std::string& key) {
  if (!v.is_string()) throw Error(typeError(key, "a string"));
  return v.get<std::string>();
}
bool flag(const json& v, const std::string& key) {
  if (!v.is_boolean()) throw Error(typeError(key, "true or false"));
  return v.get<bool>();
}
double number(const json& v, const std::string& key) {
  if (!v.is_number()) throw Error(typeError(key, "a number"));
  return v.get<double>();
}
int integer(const json& v, const std::string& key) {
  if (!v.is_number_integer() || v.get<long long>() < -1000000000LL || v.get<long long>() > 1000000000LL)
    throw Error(typeError(key, "an integer"));
  return int(v.get<long long>());
}
// A list of numbers as the command line's "A,B,C" text (--camera, --origin), or that text.
std::string numbers(const json& v, const std::string& key) {
  if (v.is_string()) return v.get<std::string>();
  if (!v.is_array()) throw Error(typeError(key, "a string or an array of numbers"));
  std::string out;
  for (const json& x : v) {
    if (!x.is_number()) throw Error(typeError(key, "a string or an array of numbers"));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x.get<double>());
    out += (out.empty() ? "" : ",") + std::string(buf);
  }
  return out;
}

}  // namespace

SnapshotArgs parseJobLine(const std::string& line) {
  json j = json::parse(line, nullptr, false);
  if (j.is_discarded()) throw Error("malformed JSON");
  if (!j.is_object()) throw Error("expected a JSON object {\"mesh\": …, \"output\": …}");
  SnapshotArgs a;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    const json& v = it.value();
    if (k == "mesh") a.mesh = text(v, k);
    else if (k == "output") a.output = text(v, k);
    else if (k == "size") a.size = text(v, k);
    else if (k == "view") a.view = text(v, k);
    else if (k == "camera") a.camera = numbers(v, k);
    else if (k == "origin") a.origin = numbers(v, k);
    else if (k == "legend") a.legend = text(v, k);
    else if (k == "highlight") {
      if (v.is_string()) a.highlight = {v.get<std::string>()};
      else if (v.is_array()) {
        for (const json& x : v) a.highlight.push_back(text(x, k));
      } else throw Error(typeError(k, "a string or an array of strings"));
    }
    else if (k == "rest") a.rest = integer(v, k);
    else if (k == "body") a.body = integer(v, k);
    else if (k == "samples") a.samples = integer(v, k);
    else if (k == "pair") a.pair = v.is_number_integer() ? std::to_string(integer(v, k)) : text(v, k);
    else if (k == "point") a.point = integer(v, k);
    else if (k == "roll") a.roll = number(v, k);
    else if (k == "gripper") a.gripper.gripper = text(v, k);
    else if (k == "unit") a.gripper.unit = text(v, k);
    else if (k == "zoom") a.zoom = number(v, k);
    else if (k == "dual_zoom") a.dual_zoom = number(v, k);
    else if (k == "hull") a.hull = flag(v, k);
    else if (k == "info_box") a.info_box = flag(v, k);
    else if (k == "face_colors") a.face_colors = flag(v, k);
    else if (k == "no_compress") a.no_compress = flag(v, k);
    else if (k == "no_labels") a.no_labels = flag(v, k);
    else if (k == "no_table") a.no_table = flag(v, k);
    else if (k == "ortho") a.ortho = flag(v, k);
    else
      throw Error("unknown key '" + k +
                  "' (keys: mesh, output, size, view, camera, origin, legend, highlight, rest, body, samples, pair, "
                  "point, roll, gripper, unit, zoom, dual_zoom, hull, info_box, face_colors, no_compress, "
                  "no_labels, no_table, ortho)");
  }
  if (a.mesh.empty()) throw Error("no \"mesh\"");
  if (a.output.empty()) throw Error("no \"output\"");
  return a;
}

JobsFile readJobsFile(const std::string& path) {
  const std::string content = readRegularFile(path, kMaxJobsFileBytes, "jobs file");
  JobsFile f;
  std::istringstream in(content);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    if (line.size() > kMaxJobLineBytes) {
      f.errors.push_back({number, "line longer than 64 KiB"});
      continue;
    }
    try {
      f.jobs.push_back({number, parseJobLine(line)});
    } catch (const Error& e) {
      f.errors.push_back({number, oneLine(e.what())});
    }
  }
  if (f.jobs.empty() && f.errors.empty()) throw Error(path, "jobs file holds no job (one JSON object a line)");
  // Nothing readable at all (a JSON array, a pretty-printed object, another format): one line.
  if (f.jobs.empty())
    throw Error(path, "no line is a job (JSON Lines: one object a line); line " + std::to_string(f.errors[0].line) +
                          ": " + f.errors[0].message);
  return f;
}

}  // namespace dg::app
