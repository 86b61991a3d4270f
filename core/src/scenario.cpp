#include "implab/scenario.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>

#include "implab/csv_text.h"

namespace implab {

namespace {

using Points = std::vector<Eigen::Vector2d>;
using FieldRef = std::variant<double*, Eigen::Vector2d*, bool*, TrajectoryKind*, PlantKind*,
                              LivePolicy*, Points*>;

struct Entry {
  ParamKey info;
  FieldRef (*field)(Scenario&);
};

constexpr double kBig = 1e300;  // "no practical limit" for ranges that only exclude non-finite
constexpr std::size_t kMaxPoints = 10000;

#define IL_FIELD(member) [](Scenario& s) -> FieldRef { return &s.member; }

// The table of keys. Ranges are the physically meaningful or numerically safe spans; the
// cross-key conditions are in validate().
const std::vector<Entry>& entries() {
  static const std::vector<Entry> kEntries = {
      {{"arm.l1", KeyType::kNumber, "m", 0.01, 5, "", "length of link 1"}, IL_FIELD(arm.l1)},
      {{"arm.l2", KeyType::kNumber, "m", 0.01, 5, "", "length of link 2"}, IL_FIELD(arm.l2)},
      {{"arm.m1", KeyType::kNumber, "kg", 0.01, 100, "", "point mass at the end of link 1"},
       IL_FIELD(arm.m1)},
      {{"arm.m2", KeyType::kNumber, "kg", 0.01, 100, "", "point mass at the end effector"},
       IL_FIELD(arm.m2)},
      {{"arm.g", KeyType::kNumber, "m/s^2", 0, 100, "", "gravity, along -Y"}, IL_FIELD(arm.g)},
      {{"control.kp", KeyType::kNumber, "1/s^2", 0, 1e8, "", "computed-torque position gain Kp"},
       IL_FIELD(control.kp)},
      {{"control.kv", KeyType::kNumber, "1/s", 0, 1e5, "", "computed-torque velocity gain Kv"},
       IL_FIELD(control.kv)},
      {{"impedance.enabled", KeyType::kBool, "", 0, 0, "", "impedance filter on (off: Pr = Pd)"},
       IL_FIELD(impedance.enabled)},
      {{"impedance.mt", KeyType::kAxes, "kg", 1e-3, 1e4, "", "target inertia Mt (X, Y)"},
       IL_FIELD(impedance.mt)},
      {{"impedance.dt", KeyType::kAxes, "N*s/m", 0, 1e6, "", "target damping Dt (X, Y)"},
       IL_FIELD(impedance.dt)},
      {{"impedance.kt", KeyType::kAxes, "N/m", 0, 1e7, "", "target stiffness Kt (X, Y)"},
       IL_FIELD(impedance.kt)},
      {{"wall.enabled", KeyType::kBool, "", 0, 0, "", "wall present (off: free space)"},
       IL_FIELD(wall.enabled)},
      {{"wall.x", KeyType::kNumber, "m", -10, 10, "", "a point on the wall's face, X"},
       IL_FIELD(wall.x)},
      {{"wall.y", KeyType::kNumber, "m", -10, 10, "", "a point on the wall's face, Y"},
       IL_FIELD(wall.y)},
      {{"wall.normal_deg", KeyType::kNumber, "deg", -360, 360, "",
        "outward normal direction from +X (180 = facing -X)"},
       IL_FIELD(wall.normal_deg)},
      {{"wall.ke", KeyType::kNumber, "N/m", 0, 1e8, "", "wall stiffness Ke"}, IL_FIELD(wall.ke)},
      {{"wall.be", KeyType::kNumber, "N*s/m", 0, 1e5, "", "wall damping Be"}, IL_FIELD(wall.be)},
      {{"wall.rigid", KeyType::kBool, "", 0, 0, "",
        "Box2D plant only: a rigid Box2D wall instead of Ke, Be"},
       IL_FIELD(wall.rigid)},
      {{"trajectory.type", KeyType::kChoice, "", 0, 0, "ramp|hold|segment|circle|waypoints",
        "kind of desired trajectory Pd(t)"},
       IL_FIELD(trajectory.kind)},
      {{"trajectory.x0", KeyType::kNumber, "m", -10, 10, "", "start X (ramp, hold, segment)"},
       IL_FIELD(trajectory.x0)},
      {{"trajectory.y0", KeyType::kNumber, "m", -10, 10, "", "start Y (ramp, hold, segment)"},
       IL_FIELD(trajectory.y0)},
      {{"trajectory.x1", KeyType::kNumber, "m", -10, 10, "", "end X (ramp, segment)"},
       IL_FIELD(trajectory.x1)},
      {{"trajectory.y1", KeyType::kNumber, "m", -10, 10, "", "end Y (ramp, segment)"},
       IL_FIELD(trajectory.y1)},
      {{"trajectory.t_end", KeyType::kNumber, "s", 1e-3, 1e6, "", "ramp duration"},
       IL_FIELD(trajectory.t_end)},
      {{"trajectory.speed", KeyType::kNumber, "m/s", 1e-6, 100, "", "segment and waypoint speed"},
       IL_FIELD(trajectory.speed)},
      {{"trajectory.cx", KeyType::kNumber, "m", -10, 10, "", "circle centre X"},
       IL_FIELD(trajectory.cx)},
      {{"trajectory.cy", KeyType::kNumber, "m", -10, 10, "", "circle centre Y"},
       IL_FIELD(trajectory.cy)},
      {{"trajectory.radius", KeyType::kNumber, "m", 0, 10, "", "circle radius"},
       IL_FIELD(trajectory.radius)},
      {{"trajectory.period", KeyType::kNumber, "s", 1e-2, 1e6, "", "circle period"},
       IL_FIELD(trajectory.period)},
      {{"trajectory.phase_deg", KeyType::kNumber, "deg", -360, 360, "", "circle phase at t = 0"},
       IL_FIELD(trajectory.phase_deg)},
      {{"trajectory.points", KeyType::kPoints, "m", -10, 10, "",
        "waypoints [[x, y], ...] (2 to 10000)"},
       IL_FIELD(trajectory.points)},
      {{"trajectory.blend", KeyType::kNumber, "s", 1e-3, 1e3, "", "waypoint blend duration"},
       IL_FIELD(trajectory.blend)},
      {{"sim.step", KeyType::kNumber, "s", 1e-6, 1e-2, "", "fixed time step h"},
       IL_FIELD(sim.step)},
      {{"sim.duration", KeyType::kNumber, "s", 0, 1e6, "",
        "length of the run, at least one sim.step"},
       IL_FIELD(sim.duration)},
      {{"sim.plant", KeyType::kChoice, "", 0, 0, "analytic|box2d", "plant that integrates the arm"},
       IL_FIELD(sim.plant)},
      {{"live.policy", KeyType::kChoice, "", 0, 0, "instant|slew|filter",
        "how a parameter changed during a run reaches its new value (gains and wall only)"},
       IL_FIELD(live.policy)},
      {{"live.rate", KeyType::kNumber, "units/s", 1e-9, 1e12, "",
        "slew rate, in each key's own unit per second (live.policy = slew)"},
       IL_FIELD(live.rate)},
      {{"live.tau", KeyType::kNumber, "s", 1e-6, 1e6, "",
        "low-pass time constant (live.policy = filter)"},
       IL_FIELD(live.tau)},
  };
  return kEntries;
}
#undef IL_FIELD

const Entry* findEntry(std::string_view key) {
  for (const auto& e : entries())
    if (key == e.info.key) return &e;
  return nullptr;
}

std::string num(double v) { return numberText(v); }

size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

[[noreturn]] void unknownKey(std::string_view key) {
  const std::string best = closestParameterKey(key);
  std::string msg = "unknown key '" + std::string(key) + "'";
  if (!best.empty()) msg += " (did you mean '" + best + "'?)";
  msg += "; `impedance-lab-cli list` shows every key";
  throw ScenarioError(std::string(key), msg);
}

// A value as the user would write it: numbers in their shortest form (-1, 1e+09, not -1.0 and
// 1000000000.0), and nan or inf as such (JSON has no word for them and would say null).
std::string shownValue(const nlohmann::json& v) {
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string out;
    appendNumber(&out, x);  // as the CSV writes numbers
    return out;
  }
  if (v.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) {
      if (i) out += ", ";
      out += shownValue(v[i]);
    }
    return out + "]";
  }
  // Replace, not throw, on invalid UTF-8: the value may be any bytes a user typed (found by
  // fuzzing: dump() threw type_error.316 from inside this error path).
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

[[noreturn]] void badValue(const ParamKey& k, const nlohmann::json& v, const std::string& why) {
  throw ScenarioError(k.key, std::string(k.key) + " = " + shownValue(v) + " " + why);
}

double checkedNumber(const ParamKey& k, const nlohmann::json& whole, const nlohmann::json& v) {
  if (!v.is_number()) badValue(k, whole, "is not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < k.min || x > k.max)
    badValue(k, whole, "is out of range: allowed " + describeRange(k));
  return x;
}

Eigen::Vector2d checkedPoint(const ParamKey& k, const nlohmann::json& whole,
                             const nlohmann::json& v) {
  if (!v.is_array() || v.size() != 2) badValue(k, whole, "needs [x, y] pairs of numbers");
  return {checkedNumber(k, whole, v[0]), checkedNumber(k, whole, v[1])};
}

nlohmann::json pointJson(const Eigen::Vector2d& p) { return nlohmann::json::array({p(0), p(1)}); }

bool choiceFromName(const std::string& name, TrajectoryKind* out) {
  return parseTrajectoryKind(name, out);
}
bool choiceFromName(const std::string& name, PlantKind* out) { return parsePlantKind(name, out); }
bool choiceFromName(const std::string& name, LivePolicy* out) { return parseLivePolicy(name, out); }
const char* choiceName(TrajectoryKind k) { return trajectoryKindName(k); }
const char* choiceName(PlantKind k) { return plantKindName(k); }
const char* choiceName(LivePolicy p) { return livePolicyName(p); }

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

std::string plantDescription(const Scenario& sc) {
  std::string d = plantKindName(sc.sim.plant);
  if (sc.wall.rigid) d += " (rigid wall)";
  return d;
}

std::string describeRange(const ParamKey& k) {
  switch (k.type) {
    case KeyType::kBool: return "true or false";
    case KeyType::kChoice: {
      std::string c = k.choices;
      std::replace(c.begin(), c.end(), '|', ',');
      return "one of " + c;
    }
    default: break;
  }
  std::string r = num(k.min) + " to " + (k.max >= kBig ? std::string("any") : num(k.max));
  if (*k.unit) r += std::string(" ") + k.unit;
  if (k.type == KeyType::kAxes) r += ", as one number or [x, y]";
  return r;
}

const std::vector<ParamKey>& parameterKeys() {
  static const std::vector<ParamKey> kKeys = [] {
    std::vector<ParamKey> keys;
    for (const auto& e : entries()) keys.push_back(e.info);
    return keys;
  }();
  return kKeys;
}

std::string lowerAscii(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string closestParameterKey(std::string_view key) {
  // Case does not count (Impedance.Kt is impedance.kt, not impedance.mt); at most 3 edits.
  const std::string wanted = lowerAscii(key);
  std::string best;
  size_t best_d = 4;
  for (const auto& e : entries()) {
    const size_t d = editDistance(wanted, lowerAscii(e.info.key));
    if (d < best_d) best_d = d, best = e.info.key;
  }
  return best;
}

const ParamKey* findParameterKey(std::string_view key) {
  const Entry* e = findEntry(key);
  return e ? &e->info : nullptr;
}

namespace {
// The value of one entry's field, as JSON (getParameter, and validate which has the entry).
nlohmann::json valueOf(const Entry& e, const Scenario& sc) {
  Scenario& s = const_cast<Scenario&>(sc);  // the accessor only reads here
  return std::visit(Overloaded{[](double* d) { return nlohmann::json(*d); },
                               [](Eigen::Vector2d* v) {
                                 return (*v)(0) == (*v)(1) ? nlohmann::json((*v)(0))
                                                           : pointJson(*v);
                               },
                               [](bool* b) { return nlohmann::json(*b); },
                               [](TrajectoryKind* k) { return nlohmann::json(choiceName(*k)); },
                               [](PlantKind* k) { return nlohmann::json(choiceName(*k)); },
                               [](LivePolicy* p) { return nlohmann::json(choiceName(*p)); },
                               [](Points* p) {
                                 nlohmann::json a = nlohmann::json::array();
                                 for (const auto& q : *p) a.push_back(pointJson(q));
                                 return a;
                               }},
                    e.field(s));
}
}  // namespace

nlohmann::json getParameter(const Scenario& sc, const ParamKey& key) {
  const Entry* e = findEntry(key.key);
  if (!e) unknownKey(key.key);
  return valueOf(*e, sc);
}

void setParameter(Scenario& sc, std::string_view key, const nlohmann::json& v) {
  const Entry* e = findEntry(key);
  if (!e) unknownKey(key);
  const ParamKey& k = e->info;
  // Every branch checks fully before it assigns, so a refused value changes nothing.
  std::visit(Overloaded{[&](double* d) { *d = checkedNumber(k, v, v); },
                        [&](Eigen::Vector2d* a) {
                          if (v.is_array()) {
                            if (v.size() != 2) badValue(k, v, "needs one number or [x, y]");
                            *a = checkedPoint(k, v, v);
                          } else {
                            const double x = checkedNumber(k, v, v);
                            *a = Eigen::Vector2d(x, x);
                          }
                        },
                        [&](bool* b) {
                          if (v.is_boolean()) {
                            *b = v.get<bool>();
                          } else if (v.is_string() && (v == "on" || v == "off")) {
                            *b = v == "on";
                          } else {
                            badValue(k, v,
                                     "is not a boolean: use true or false (or \"on\", \"off\")");
                          }
                        },
                        [&](auto* choice) {
                          using T = std::remove_pointer_t<decltype(choice)>;
                          if constexpr (std::is_same_v<T, Points>) {
                            if (!v.is_array()) badValue(k, v, "needs a list [[x, y], ...]");
                            if (v.size() > kMaxPoints)
                              badValue(k, v.size(), "points are too many: at most 10000");
                            Points pts;
                            for (const auto& p : v) pts.push_back(checkedPoint(k, v, p));
                            *choice = std::move(pts);
                          } else {
                            T parsed{};
                            if (!v.is_string() || !choiceFromName(v.get<std::string>(), &parsed))
                              badValue(k, v, "is not allowed: use " + describeRange(k));
                            *choice = parsed;
                          }
                        }},
             e->field(sc));
}

// A command-line value (scenario.h): JSON, with nan and inf (which JSON has no words for) taken as
// the numbers they name, alone or as elements of a list ([1, nan]), so that they are refused as
// numbers out of range, as Python's float('nan') is, not as words. Anything else that is not JSON
// (plain words such as box2d or on) is taken as text, and the key then refuses it or takes it.
nlohmann::json commandLineValue(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t"), last = text.find_last_not_of(" \t");
  const std::string_view trimmed =
      first == std::string_view::npos ? std::string_view{} : text.substr(first, last - first + 1);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
  }
  // A number JSON has no word for, or cannot hold: nan, inf, infinity (any case, signed), and
  // 1e400 (JSON's parser throws out_of_range: found by fuzzing), the infinity it rounds to; and
  // the decimals JSON refuses but people type (.5, 5., +5), as every other option reads them.
  // strtod reads them all. Hexadecimal (0x10) stays text, refused as not a number.
  const std::string whole(trimmed);
  char* end = nullptr;
  const double v = std::strtod(whole.c_str(), &end);
  const bool decimal = whole.find_first_not_of("+-0123456789.eE") == std::string::npos;
  if (!whole.empty() && end == whole.c_str() + whole.size() && (!std::isfinite(v) || decimal))
    return v;
  if (trimmed.size() >= 2 && trimmed.front() == '[' && trimmed.back() == ']') {
    // Not JSON as a whole: its elements one by one, split at the commas of this level outside
    // quotes. A list with an empty element or unbalanced brackets stays text, refused as such.
    nlohmann::json list = nlohmann::json::array();
    const std::string_view inner = trimmed.substr(1, trimmed.size() - 2);
    int depth = 0;
    bool quoted = false, ok = true;
    size_t from = 0;
    for (size_t i = 0; i <= inner.size() && ok; ++i) {
      const char c = i < inner.size() ? inner[i] : ',';
      if (quoted) {
        if (c == '\\')
          ++i;  // an escaped character, a quote among them
        else if (c == '"')
          quoted = false;
        continue;
      }
      if (c == '"') quoted = true;
      if (c == '[') ++depth;
      if (c == ']') ok = --depth >= 0;
      if (c == ',' && depth == 0) {
        const std::string_view item = inner.substr(from, i - from);
        ok = item.find_first_not_of(" \t") != std::string_view::npos;
        if (ok) list.push_back(commandLineValue(item));
        from = i + 1;
      }
    }
    if (ok && depth == 0 && !quoted) return list;
  }
  return std::string(text);
}

void applyOverride(Scenario& sc, std::string_view assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ScenarioError(std::string(assignment), "--set '" + std::string(assignment) +
                                                     "' is not KEY=VALUE (e.g. impedance.kt=90)");
  const std::string key(assignment.substr(0, eq));
  setParameter(sc, key, commandLineValue(assignment.substr(eq + 1)));
}

void validate(const Scenario& sc) {
  // 1. Every key on its own: type and range (the same check as setParameter). A scratch
  // scenario receives each value, so the check is exactly set's.
  Scenario probe;
  for (const auto& e : entries()) setParameter(probe, e.info.key, valueOf(e, sc));
  // 2. Conditions that join several keys.
  if (const std::string why = trajectoryProblem(sc.trajectory); !why.empty())
    throw ScenarioError("trajectory.points", why);
  if (sc.sim.duration < sc.sim.step)
    throw ScenarioError("sim.duration",
                        "sim.duration = " + num(sc.sim.duration) +
                            " s is shorter than one step (sim.step = " + num(sc.sim.step) + " s)");
  const double rho = innerLoopSpectralRadius(sc.control.kp, sc.control.kv, sc.sim.step);
  if (!(rho < 1.0 - 1e-12)) {
    std::ostringstream os;
    os << "sim.step = " << num(sc.sim.step) << " s with control.kp = " << num(sc.control.kp)
       << " and control.kv = " << num(sc.control.kv)
       << " makes the sampled inner loop unstable (spectral radius " << rho
       << ", must be below 1): ";
    // MODEL.md's A has det A = 1 − Kv h + Kp h²/2 and trace 2 − Kv h − Kp h²/2; by Jury's test
    // ρ(A) < 1 exactly when Kp > 0 and Kp h/2 < Kv < 2/h, a window that exists while Kp h² < 4.
    const double h = sc.sim.step, kp = sc.control.kp, kv = sc.control.kv;
    if (!(kp > 0.0)) {
      os << "control.kp must be above 0 (with Kp = 0 nothing pulls the arm to its reference)";
    } else if (!(kp * h * h < 4.0)) {
      os << "reduce sim.step below 2/sqrt(Kp) = " << num(2.0 / std::sqrt(kp))
         << " s (at this step no Kv is stable)";
    } else {
      os << "control.kv must lie between Kp*h/2 = " << num(0.5 * kp * h)
         << " and 2/h = " << num(2.0 / h) << " 1/s at this step";
      if (kv > 0.0 && !(kv > 0.5 * kp * h))
        os << ", or reduce sim.step below 2*Kv/Kp = " << num(2.0 * kv / kp) << " s";
      else if (kv > 0.0 && !(kv * h < 2.0))
        os << ", or reduce sim.step below 2/Kv = " << num(2.0 / kv) << " s";
    }
    throw ScenarioError("sim.step", os.str());
  }
  if (sc.wall.rigid && sc.sim.plant != PlantKind::kBox2D)
    throw ScenarioError("wall.rigid",
                        "wall.rigid = true needs sim.plant = box2d (the analytic plant has only "
                        "the spring-damper wall)");
}

}  // namespace implab
