// The sweep's CSV rows and JSON record.
#include <charconv>
#include <cmath>

#include "implab/csv_text.h"
#include "implab/scenario_io.h"
#include "implab/sweep.h"

namespace implab {

std::string sweepValueText(const nlohmann::json& v) {
  std::string s;
  if (v.is_number_integer()) {
    char buf[32];
    const auto r = v.is_number_unsigned()
                       ? std::to_chars(buf, buf + sizeof buf, v.get<std::uint64_t>())
                       : std::to_chars(buf, buf + sizeof buf, v.get<std::int64_t>());
    s.assign(buf, r.ptr);
  } else if (v.is_number()) {
    appendNumber(&s, v.get<double>());
  } else if (v.is_string()) {
    appendCsvText(&s, v.get<std::string>());
  } else if (v.is_boolean()) {
    s = v.get<bool>() ? "true" : "false";
  } else {
    appendCsvText(&s, v.dump());
  }
  return s;
}

std::string sweepCsvHeader(const SweepSpec& spec) {
  std::string h = "run";
  for (const auto& a : spec.axes) {
    h += ',';
    appendCsvText(&h, a.key);
  }
  h += ",status";
  for (const auto& c : metricColumns()) {
    h += ',';
    h += c.name;
  }
  h += ",message\n";
  return h;
}

void appendSweepCsvRow(std::string* out, const SweepRow& row) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, row.run);
  out->append(buf, r.ptr);
  for (const auto& v : row.values) {
    out->push_back(',');
    out->append(sweepValueText(v));
  }
  out->push_back(',');
  out->append(runStatusName(row.metrics.status));
  for (const auto& c : metricColumns()) {
    out->push_back(',');
    const double v = *metricValue(row.metrics, c.name);
    if (!std::isnan(v)) appendNumber(out, v);  // contact_losses: a whole number prints as one
  }
  out->push_back(',');
  appendCsvText(out, row.metrics.message);
  out->push_back('\n');
}

nlohmann::ordered_json sweepIdentity(const SweepSpec& spec) {
  nlohmann::ordered_json id;
  id["scenario"] = orderedScenarioJson(spec.base);
  id["grid"] = nlohmann::ordered_json::array();
  for (const auto& a : spec.axes) id["grid"].push_back(a.toJson());
  id["random"] = spec.random ? nlohmann::ordered_json(*spec.random) : nullptr;
  id["seed"] = spec.random ? nlohmann::ordered_json(spec.seed) : nullptr;
  id["runs"] = sweepRunCount(spec);
  id["columns"] = sweepCsvHeader(spec).substr(0, sweepCsvHeader(spec).size() - 1);
  return id;
}

nlohmann::ordered_json sweepRecord(const SweepSpec& spec, const SweepSummary& s,
                                   const std::string& csv_name, const std::string& version,
                                   double wall_clock_s) {
  nlohmann::ordered_json j;
  j["sweep"] = sweepIdentity(spec);
  nlohmann::ordered_json out;
  out["shard"] = std::to_string(spec.shard_k) + "/" + std::to_string(spec.shard_n);
  out["csv"] = csv_name;
  out["rows"] = s.done;
  out["ok"] = s.ok;
  out["diverged"] = s.diverged;
  out["refused"] = s.refused;
  out["version"] = version;
  out["wall_clock_s"] = wall_clock_s;
  j["output"] = out;
  return j;
}

}  // namespace implab
