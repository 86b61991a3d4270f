#include "implab/run_log.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

namespace implab {

namespace {
void put(std::string* out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip, locale-free
  out->append(buf, r.ptr);
  out->push_back(',');
}
}  // namespace

std::string_view csvHeader() {
  return "t,x,y,xd,yd,xr,yr,fx,fy,q1,q2,dq1,dq2,u1,u2,vx,vy,ex,ey,penetration,contact,out_of_reach,"
         "kinetic,potential\n";
}

void appendCsvRow(std::string* out, const Snapshot& s) {
  put(out, s.t);
  for (const Eigen::Vector2d* v :
       {&s.x, &s.pd, &s.pr, &s.f, &s.joints.q, &s.joints.qd, &s.u, &s.xd, &s.e}) {
    put(out, (*v)(0));
    put(out, (*v)(1));
  }
  put(out, s.penetration);
  out->append(s.contact ? "1," : "0,");
  out->append(s.out_of_reach ? "1," : "0,");
  put(out, s.kinetic);
  put(out, s.potential);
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

nlohmann::ordered_json runRecord(const Scenario& sc, bool diverged, const std::string& message,
                                 long steps, double t_end, double sample,
                                 const std::string& csv_name, const RunMetrics& metrics) {
  nlohmann::ordered_json side;
  side["scenario"] = orderedScenarioJson(sc);
  nlohmann::ordered_json run;
  run["status"] = diverged ? "diverged" : "ok";
  if (diverged) run["message"] = message;
  run["plant"] = plantDescription(sc);
  run["steps"] = steps;
  run["t_end_s"] = t_end;
  run["sample_s"] = sample;
  run["csv"] = csv_name;
  run["metrics"] = metricsJson(metrics);
  side["run"] = run;
  return side;
}

}  // namespace implab
