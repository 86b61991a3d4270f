#include "implab/run_log.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "implab/atomic_file.h"
#include "implab/csv_text.h"

namespace implab {

const std::vector<CsvColumn>& csvColumns() {
  static const std::vector<CsvColumn> kColumns = {
      {"t", "s", false, [](const Snapshot& s) -> double { return s.t; }},
      {"x", "m", false, [](const Snapshot& s) -> double { return s.x(0); }},
      {"y", "m", false, [](const Snapshot& s) -> double { return s.x(1); }},
      {"xd", "m", false, [](const Snapshot& s) -> double { return s.pd(0); }},
      {"yd", "m", false, [](const Snapshot& s) -> double { return s.pd(1); }},
      {"xr", "m", false, [](const Snapshot& s) -> double { return s.pr(0); }},
      {"yr", "m", false, [](const Snapshot& s) -> double { return s.pr(1); }},
      {"fx", "N", false, [](const Snapshot& s) -> double { return s.f(0); }},
      {"fy", "N", false, [](const Snapshot& s) -> double { return s.f(1); }},
      {"q1", "rad", false, [](const Snapshot& s) -> double { return s.joints.q(0); }},
      {"q2", "rad", false, [](const Snapshot& s) -> double { return s.joints.q(1); }},
      {"dq1", "rad/s", false, [](const Snapshot& s) -> double { return s.joints.qd(0); }},
      {"dq2", "rad/s", false, [](const Snapshot& s) -> double { return s.joints.qd(1); }},
      {"u1", "N*m", false, [](const Snapshot& s) -> double { return s.u(0); }},
      {"u2", "N*m", false, [](const Snapshot& s) -> double { return s.u(1); }},
      {"vx", "m/s", false, [](const Snapshot& s) -> double { return s.xd(0); }},
      {"vy", "m/s", false, [](const Snapshot& s) -> double { return s.xd(1); }},
      {"ex", "m", false, [](const Snapshot& s) -> double { return s.e(0); }},
      {"ey", "m", false, [](const Snapshot& s) -> double { return s.e(1); }},
      {"penetration", "m", false, [](const Snapshot& s) -> double { return s.penetration; }},
      {"contact", "", true, [](const Snapshot& s) -> double { return s.contact ? 1.0 : 0.0; }},
      {"out_of_reach", "", true,
       [](const Snapshot& s) -> double { return s.out_of_reach ? 1.0 : 0.0; }},
      {"kinetic", "J", false, [](const Snapshot& s) -> double { return s.kinetic; }},
      {"potential", "J", false, [](const Snapshot& s) -> double { return s.potential; }},
      // Energy and passivity (energy.h), at the end so that older readers keep their columns.
      {"target_spring", "J", false,
       [](const Snapshot& s) -> double { return s.energy.target_spring; }},
      {"target_kinetic", "J", false,
       [](const Snapshot& s) -> double { return s.energy.target_kinetic; }},
      {"wall_spring", "J", false, [](const Snapshot& s) -> double { return s.energy.wall_spring; }},
      {"dissipated_dt", "J", false,
       [](const Snapshot& s) -> double { return s.energy.dissipated_dt; }},
      {"dissipated_be", "J", false,
       [](const Snapshot& s) -> double { return s.energy.dissipated_be; }},
      {"work_u", "J", false, [](const Snapshot& s) -> double { return s.energy.work_u; }},
      {"work_contact", "J", false,
       [](const Snapshot& s) -> double { return s.energy.work_contact; }},
      {"contact_power", "W", false,
       [](const Snapshot& s) -> double { return s.energy.contact_power; }},
      {"energy_balance", "J", false, [](const Snapshot& s) -> double { return s.energy.balance; }},
      {"port_released", "J", false,
       [](const Snapshot& s) -> double { return s.energy.port_released; }},
      {"nonpassive", "", true,
       [](const Snapshot& s) -> double { return s.energy.nonpassive ? 1.0 : 0.0; }},
      {"nonpassive_t", "s", false,
       [](const Snapshot& s) -> double { return s.energy.nonpassive_t; }},
  };
  return kColumns;
}

std::string_view csvHeader() {
  static const std::string kHeader = [] {
    std::string h;
    for (const CsvColumn& c : csvColumns()) h += std::string(h.empty() ? "" : ",") + c.name;
    return h + "\n";
  }();
  return kHeader;
}

void appendCsvRow(std::string* out, const Snapshot& s) {
  for (const CsvColumn& c : csvColumns()) {
    if (c.flag)
      out->append(c.value(s) != 0.0 ? "1," : "0,");
    else {
      if (std::string_view(c.unit) == "s")  // t and nonpassive_t
        appendTime(out, c.value(s));
      else
        appendNumber(out, c.value(s));
      out->push_back(',');
    }
  }
  out->back() = '\n';
}

nlohmann::ordered_json metricsJson(const RunMetrics& m) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& c : metricColumns()) {
    const double v = *metricValue(m, c.name);
    if (std::isnan(v))
      j[c.name] = nullptr;
    else if (std::string_view(c.name) == "contact_losses")
      j[c.name] = m.contact_losses;
    else
      j[c.name] = v;
  }
  return j;
}

std::string recordPathFor(const std::string& csv_path) {
  std::filesystem::path p(csv_path);
  if (p.extension() == ".csv") return p.replace_extension(".json").string();
  return csv_path + ".json";
}

std::string recordPathBeside(const std::string& csv_path) {
  if (csv_path.empty() || csv_path == "-") return {};
  try {
    if (resolveOutputTarget(csv_path).kind != TargetKind::kFile) return {};
  } catch (const std::exception&) {
    return {};
  }
  return recordPathFor(csv_path);
}

nlohmann::ordered_json runRecord(const Scenario& sc, bool diverged, const std::string& message,
                                 long steps, long resets, double t_end, double sample,
                                 const std::string& csv_name, const RunMetrics& metrics) {
  nlohmann::ordered_json side;
  side["scenario"] = orderedScenarioJson(sc);
  nlohmann::ordered_json run;
  run["status"] = diverged ? "diverged" : "ok";
  if (diverged) run["message"] = message;
  run["plant"] = plantDescription(sc);
  run["steps"] = steps;
  if (resets > 0) run["resets"] = resets;
  run["t_end_s"] = t_end;
  run["sample_s"] = sample;
  run["csv"] =
      csv_name.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(csv_name);
  run["metrics"] = metricsJson(metrics);
  side["run"] = run;
  return side;
}

}  // namespace implab
