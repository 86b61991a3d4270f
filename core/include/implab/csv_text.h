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

// A time [s] in fixed notation, still the shortest text that reads back to the same double:
// 0.0001 rather than 1e-04, which spreadsheets and readers of the time column expect. Times far
// from a step's scale (below 1e-6 s or above 1e15 s) keep the shortest form.
inline void appendTime(std::string* out, double t) {
  char buf[48];
  const double a = t < 0.0 ? -t : t;
  const auto r = (a == 0.0 || (a >= 1e-6 && a < 1e15))
                     ? std::to_chars(buf, buf + sizeof buf, t, std::chars_format::fixed)
                     : std::to_chars(buf, buf + sizeof buf, t);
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
