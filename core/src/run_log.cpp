#include "implab/run_log.h"

#include <algorithm>
#include <charconv>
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
         "kinetic,potential,target_spring,target_kinetic,wall_spring,dissipated_dt,dissipated_be,"
         "work_u,work_contact,contact_power,energy_balance,port_released,nonpassive,nonpassive_t\n";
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
  const EnergyFigures& g = s.energy;
  for (double v :
       {g.target_spring, g.target_kinetic, g.wall_spring, g.dissipated_dt, g.dissipated_be,
        g.work_u, g.work_contact, g.contact_power, g.balance, g.port_released})
    put(out, v);
  out->append(g.nonpassive ? "1," : "0,");
  put(out, g.nonpassive_t);
  out->back() = '\n';
}

void RunStats::add(const Snapshot& s, double h) {
  const double f = s.f.norm();
  if (s.contact && first_contact_t < 0.0) first_contact_t = s.t;
  peak_force = std::max(peak_force, f);
  final_force = f;
  peak_penetration = std::max(peak_penetration, s.penetration);
  if (s.out_of_reach) time_out_of_reach += h;
}

nlohmann::ordered_json RunStats::toJson() const {
  nlohmann::ordered_json j;
  j["first_contact_s"] = first_contact_t < 0.0 ? nlohmann::ordered_json(nullptr)
                                               : nlohmann::ordered_json(first_contact_t);
  j["peak_force_n"] = peak_force;
  j["final_force_n"] = final_force;
  j["peak_penetration_m"] = peak_penetration;
  j["time_out_of_reach_s"] = time_out_of_reach;
  return j;
}

std::string recordPathFor(const std::string& csv_path) {
  std::filesystem::path p(csv_path);
  if (p.extension() == ".csv") return p.replace_extension(".json").string();
  return csv_path + ".json";
}

nlohmann::ordered_json runRecord(const Scenario& sc, bool diverged, const std::string& message,
                                 long steps, double t_end, double sample,
                                 const std::string& csv_name, const RunStats& stats) {
  nlohmann::ordered_json side;
  side["scenario"] = orderedScenarioJson(sc);
  nlohmann::ordered_json run;
  run["status"] = diverged ? "diverged" : "ok";
  if (diverged) run["message"] = message;
  run["plant"] = plantDescription(sc);
  run["steps"] = steps;
  run["t_end_s"] = t_end;
  run["sample_s"] = sample;
  run["csv"] =
      csv_name.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(csv_name);
  run["summary"] = stats.toJson();
  side["run"] = run;
  return side;
}

}  // namespace implab
