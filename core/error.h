#pragma once
// One error type for everything the tool refuses: the message names the file and the problem,
// so the command line can print it as one line and exit non-zero.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace dg {

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  // "FILE: problem" — the form every user-facing failure takes.
  Error(const std::string& file, const std::string& problem)
      : std::runtime_error(file.empty() ? problem : file + ": " + problem) {}
};

// The message with line breaks and other control characters written as \n, \t, \xNN, so that
// a file name holding them cannot split the one-line error.
inline std::string oneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace dg
