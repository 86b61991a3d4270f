// What a run leaves behind: CSV rows of snapshots, and its metrics in a JSON record.
//
// CSV columns (SI units; f is the force of the arm on the wall, MODEL.md's sign):
//   t,x,y,xd,yd,xr,yr,fx,fy,q1,q2,dq1,dq2,u1,u2,vx,vy,ex,ey,penetration,contact,out_of_reach,
//   kinetic,potential,target_spring,target_kinetic,wall_spring,dissipated_dt,dissipated_be,
//   work_u,work_contact,contact_power,energy_balance,port_released,nonpassive,nonpassive_t
// (xd, yd) is the desired Pd, (xr, yr) the modified Pr = Pd − e before any reach clamp, (vx, vy)
// the end-effector velocity, (ex, ey) the impedance filter's e. The energy columns [J, W] are
// EnergyFigures (energy.h): nonpassive is 1 while the passivity observer fails, nonpassive_t the
// first time it did (−1: never). Numbers are written in the shortest
// form that reads back to the same double, with '.' whatever the locale.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "implab/metrics.h"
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

// The metrics as a JSON object, one member per metricColumns() name; null for an empty value.
nlohmann::ordered_json metricsJson(const RunMetrics& m);

// Where a run's JSON record goes beside its CSV: FILE.csv → FILE.json; a name without the .csv
// ending gets .json appended. Only for a CSV that is a regular file (AtomicFile::isFile): a FIFO,
// a device or standard output never gets a record beside it.
std::string recordPathFor(const std::string& csv_path);
// The record beside a CSV, by that rule: recordPathFor(csv_path) when the CSV is, or becomes, a
// regular file; "" for "-" (standard output), a FIFO, a device, or a path that cannot be written
// (which its writer then refuses). The one test of whether a record goes beside a CSV, for every
// writer and every check made before one writes.
std::string recordPathBeside(const std::string& csv_path);

// The JSON record of a run (beside its CSV, or where --json says): the full scenario (loadable as
// a scenario file) and the run's status, plant, steps (all of them, across resets), the resets
// when there were any, t_end (the run's clock, since the last reset), sample interval, CSV name
// (null when the rows went nowhere, "-" for standard output) and metrics (run.metrics).
nlohmann::ordered_json runRecord(const Scenario& sc, bool diverged, const std::string& message,
                                 long steps, long resets, double t_end, double sample,
                                 const std::string& csv_name, const RunMetrics& metrics);

}  // namespace implab
