// Reference curves from other tools (Simulink, MuJoCo, a lab measurement), read from CSV.
//
// A reference is a time column and any of x, y [m] (end-effector position) and fx, fy [N] (force
// of the arm on its surroundings, MODEL.md's sign), found by header name, case-insensitively,
// spaces and quotes around names ignored. The time column is "t" or "time" unless the map names
// it. A ReferenceColumnMap lets a GUI dialog map other names (e.g. "pos_x" → x). Rows: numbers,
// '.' as the decimal point, comma-separated; empty lines and lines starting with '#' are skipped.
//
// Refused with a ScenarioError naming the reason (field "compare"): no time column, no usable
// column, a cell that is not a finite number, a short row, time not strictly increasing, fewer
// than one row, and (checkOverlap) no reference time within the run's span.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace implab {

enum class RefQuantity { kX = 0, kY, kFx, kFy };
constexpr int kRefQuantities = 4;
const char* refQuantityName(RefQuantity q);  // "x", "y", "fx", "fy"
const char* refQuantityUnit(RefQuantity q);  // "m" or "N"

// Which header names hold what. Empty: the default ("t"/"time", "x", "y", "fx", "fy"); "-": the
// quantity is not read even if a column of that name exists.
struct ReferenceColumnMap {
  std::string time;
  std::array<std::string, kRefQuantities> columns;
};

struct ReferenceCurve {
  std::string source;                       // the file, for messages
  std::vector<double> t;                    // strictly increasing [s]
  std::vector<RefQuantity> quantities;      // the columns found, in x, y, fx, fy order
  std::vector<std::vector<double>> values;  // values[c][i]: quantity c at t[i]
};

// The header names of a CSV text (its first non-comment line), trimmed, as written.
std::vector<std::string> csvColumnNames(std::string_view text);

ReferenceCurve parseReferenceCsv(std::string_view text, const ReferenceColumnMap& map = {},
                                 const std::string& source = "reference");
// Reads the file (a ScenarioError when it cannot be read) and parses it.
ReferenceCurve loadReferenceCsv(const std::string& path, const ReferenceColumnMap& map = {});

// Throws unless some reference time lies within [t0, t1] (the run's span) [s].
void checkOverlap(const ReferenceCurve& ref, double t0, double t1);

}  // namespace implab
