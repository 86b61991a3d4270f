// The text of every number and word in the project's CSV files (run, sweep, Bode, runs table):
// numbers in shortest round-trip form (std::to_chars: locale-free, reads back to the same double),
// words quoted only when they hold a comma, a quote or a line break (RFC 4180).
#pragma once

#include <charconv>
#include <string>
#include <string_view>

namespace implab {

inline void appendNumber(std::string* out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

inline std::string numberText(double v) {
  std::string s;
  appendNumber(&s, v);
  return s;
}

inline void appendCsvText(std::string* out, std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) {
    out->append(s);
    return;
  }
  out->push_back('"');
  for (char c : s) {
    if (c == '"') out->push_back('"');
    out->push_back(c);
  }
  out->push_back('"');
}

}  // namespace implab
