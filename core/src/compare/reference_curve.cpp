#include "implab/reference_curve.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "implab/scenario.h"
#include "implab/scenario_io.h"

namespace implab {

namespace {
[[noreturn]] void refuseCurve(const std::string& source, const std::string& why) {
  throw ScenarioError("compare", "reference '" + source + "': " + why);
}

std::string_view trimView(std::string_view s) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '"' || c == '\''; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(trimView(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

// The data lines (no comments, no blank lines), each with its 1-based line number.
std::vector<std::pair<int, std::string_view>> dataLines(std::string_view text) {
  // A UTF-8 byte order mark, as spreadsheets write it ("CSV UTF-8"), is not part of the header.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<std::pair<int, std::string_view>> lines;
  int number = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    ++number;
    const std::string_view t = trimView(line);
    if (!t.empty() && t.front() != '#') lines.emplace_back(number, line);
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

// The column named `wanted` (case ignored), −1 when there is none; a name that appears twice is
// refused, since either column could be the one meant.
int findColumn(const std::vector<std::string_view>& names, const std::string& wanted,
               const std::string& source) {
  const std::string w = lowerAscii(wanted);
  int found = -1;
  for (size_t i = 0; i < names.size(); ++i) {
    if (lowerAscii(names[i]) != w) continue;
    if (found >= 0)
      refuseCurve(source, "the header names '" + wanted + "' twice (columns " +
                              std::to_string(found + 1) + " and " + std::to_string(i + 1) +
                              "): which one is meant is not clear");
    found = static_cast<int>(i);
  }
  return found;
}
}  // namespace

const char* refQuantityName(RefQuantity q) {
  static const char* kNames[kRefQuantities] = {"x", "y", "fx", "fy"};
  return kNames[static_cast<int>(q)];
}

const char* refQuantityUnit(RefQuantity q) {
  return q == RefQuantity::kX || q == RefQuantity::kY ? "m" : "N";
}

std::vector<std::string> csvColumnNames(std::string_view text) {
  const auto lines = dataLines(text);
  std::vector<std::string> names;
  if (lines.empty()) return names;
  for (std::string_view c : splitCells(lines.front().second)) names.emplace_back(c);
  return names;
}

ReferenceCurve parseReferenceCsv(std::string_view text, const ReferenceColumnMap& map,
                                 const std::string& source) {
  const auto lines = dataLines(text);
  if (lines.empty()) refuseCurve(source, "the file is empty (a header line is needed)");
  const std::vector<std::string_view> header = splitCells(lines.front().second);

  int time_col = -1;
  if (!map.time.empty()) {
    time_col = findColumn(header, map.time, source);
    if (time_col < 0) refuseCurve(source, "no time column named '" + map.time + "'");
  } else {
    time_col = findColumn(header, "t", source);
    const int time_named = findColumn(header, "time", source);
    if (time_col >= 0 && time_named >= 0)
      refuseCurve(source,
                  "the header has both a 't' and a 'time' column: which one is the time is "
                  "not clear (rename one, or map the time column)");
    if (time_col < 0) time_col = time_named;
    if (time_col < 0) refuseCurve(source, "no time column (a column named t or time is needed)");
  }
  ReferenceCurve ref;
  ref.source = source;
  std::vector<int> cols;
  for (int q = 0; q < kRefQuantities; ++q) {
    const std::string& mapped = map.columns[q];
    if (mapped == "-") continue;
    const std::string name = mapped.empty() ? refQuantityName(RefQuantity(q)) : mapped;
    const int c = findColumn(header, name, source);
    if (c < 0) {
      if (!mapped.empty()) refuseCurve(source, "no column named '" + mapped + "'");
      continue;
    }
    ref.quantities.push_back(RefQuantity(q));
    cols.push_back(c);
  }
  if (cols.empty())
    refuseCurve(
        source,
        "no usable column: none of x, y, fx, fy is in the header (rename the columns in the "
        "file, or map them in the desktop program's reference dialog)");
  ref.values.assign(cols.size(), {});

  auto number = [&](std::string_view cell, int line, std::string_view column) {
    double v = 0.0;
    const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (r.ec != std::errc() || r.ptr != cell.data() + cell.size() || !std::isfinite(v))
      refuseCurve(source, "line " + std::to_string(line) + ", column " + std::string(column) +
                              ": '" + std::string(cell) + "' is not a finite number");
    return v;
  };
  // Every row has the header's cells: a row with more or fewer (a stray or missing comma) would
  // put its numbers under the wrong columns.
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto [line, textline] = lines[i];
    const std::vector<std::string_view> cells = splitCells(textline);
    if (cells.size() != header.size())
      refuseCurve(source, "line " + std::to_string(line) + " has " + std::to_string(cells.size()) +
                              " cells, the header " + std::to_string(header.size()) +
                              " (a stray or missing comma?): every row needs the header's " +
                              std::to_string(header.size()));
    const double t = number(cells[time_col], line, header[time_col]);
    if (!ref.t.empty() && !(t > ref.t.back())) {
      std::ostringstream os;
      os.precision(10);
      os << "time is not strictly increasing at line " << line << " (t = " << t
         << " s after t = " << ref.t.back() << " s)";
      refuseCurve(source, os.str());
    }
    ref.t.push_back(t);
    for (size_t c = 0; c < cols.size(); ++c)
      ref.values[c].push_back(number(cells[cols[c]], line, header[cols[c]]));
  }
  if (ref.t.empty()) refuseCurve(source, "no data rows after the header");
  return ref;
}

ReferenceCurve loadReferenceCsv(const std::string& path, const ReferenceColumnMap& map) {
  return parseReferenceCsv(readInputFile(path, "reference", "compare"), map, path);
}

void checkOverlap(const ReferenceCurve& ref, double t0, double t1) {
  const auto it = std::lower_bound(ref.t.begin(), ref.t.end(), t0);
  if (it != ref.t.end() && *it <= t1) return;
  std::ostringstream os;
  os << "no overlap with the run: the reference spans t = " << ref.t.front() << " to "
     << ref.t.back() << " s, the run t = " << t0 << " to " << t1 << " s";
  refuseCurve(ref.source, os.str());
}

}  // namespace implab
