// What a run leaves behind: CSV rows of snapshots, and summary statistics.
//
// CSV columns (SI units; f is the force of the arm on the wall, MODEL.md's sign):
//   t,x,y,xd,yd,xr,yr,fx,fy,q1,q2,dq1,dq2,u1,u2,vx,vy,ex,ey,penetration,contact,out_of_reach,
//   kinetic,potential
// (xd, yd) is the desired Pd, (xr, yr) the modified Pr = Pd − e before any reach clamp, (vx, vy)
// the end-effector velocity, (ex, ey) the impedance filter's e. Numbers are written in the shortest
// form that reads back to the same double, with '.' whatever the locale.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "implab/scenario_io.h"
#include "implab/simulator.h"

namespace implab {

// One CSV column: its name, unit and how it reads a snapshot. The table (csvColumns()) is the one
// place that defines the columns: the header, every row and the Python module's arrays follow it.
struct CsvColumn {
  const char* name;                  // e.g. "fx"
  const char* unit;                  // e.g. "N"; empty for flags
  bool flag;                         // written as 0 or 1
  double (*value)(const Snapshot&);  // the number written (0 or 1 for a flag)
};
const std::vector<CsvColumn>& csvColumns();

std::string_view csvHeader();  // the column names, comma-separated, with its newline
void appendCsvRow(std::string* out, const Snapshot& s);

// Figures a user asks of a run, accumulated one snapshot at a time.
struct RunStats {
  double first_contact_t = -1.0;   // [s], −1 when the arm never touched the wall
  double peak_force = 0.0;         // max |f| [N]
  double final_force = 0.0;        // |f| at the last snapshot [N]
  double peak_penetration = 0.0;   // max δ [m]
  double time_out_of_reach = 0.0;  // [s]
  void add(const Snapshot& s, double h);
  nlohmann::ordered_json toJson() const;
};

// Where a run's JSON record goes beside its CSV: FILE.csv → FILE.json; a name without the .csv
// ending gets .json appended.
std::string recordPathFor(const std::string& csv_path);

// The JSON record written beside a run's CSV: the full scenario (loadable as a scenario file)
// and the run's status, plant, steps, sample interval and summary.
nlohmann::ordered_json runRecord(const Scenario& sc, bool diverged, const std::string& message,
                                 long steps, double t_end, double sample,
                                 const std::string& csv_name, const RunStats& stats);

}  // namespace implab
