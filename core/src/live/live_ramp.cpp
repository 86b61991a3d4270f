#include "implab/live_ramp.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace implab {

namespace {

// Channel i of a scenario: the ramped scalars in a fixed order (kChannels of them). Indices 8 and
// up are the wall's.
constexpr int kFirstWallChannel = 8;

double& channel(Scenario& s, int i) {
  switch (i) {
    case 0: return s.control.kp;
    case 1: return s.control.kv;
    case 2: return s.impedance.mt(0);
    case 3: return s.impedance.mt(1);
    case 4: return s.impedance.dt(0);
    case 5: return s.impedance.dt(1);
    case 6: return s.impedance.kt(0);
    case 7: return s.impedance.kt(1);
    case 8: return s.wall.x;
    case 9: return s.wall.y;
    case 10: return s.wall.normal_deg;
    case 11: return s.wall.ke;
    default: return s.wall.be;
  }
}

double channel(const Scenario& s, int i) { return channel(const_cast<Scenario&>(s), i); }

}  // namespace

bool LiveRamps::takesPolicy(const std::string& key) {
  static const char* const kKeys[] = {
      "control.kp", "control.kv", "impedance.mt",    "impedance.dt", "impedance.kt",
      "wall.x",     "wall.y",     "wall.normal_deg", "wall.ke",      "wall.be"};
  return std::any_of(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return key == k; });
}

void LiveRamps::retarget(const Scenario& in_force, const Scenario& next, long k) {
  const bool settings_changed = !(next.live == live_) || next.sim.step != h_;
  live_ = next.live;
  h_ = next.sim.step;
  if (next.sim.step != in_force.sim.step || live_.policy == LivePolicy::kInstant) {
    active_ = 0;  // a new h ends every ramp, as instant does
    return;
  }
  for (int i = 0; i < kChannels; ++i) {
    const unsigned bit = 1u << i;
    const double now = channel(in_force, i), target = channel(next, i);
    if (now == target) {
      active_ &= ~bit;
      continue;
    }
    if ((active_ & bit) && !settings_changed && seg_[size_t(i)].to == target) continue;
    seg_[size_t(i)] = {now, target, k};
    active_ |= bit;
  }
}

bool LiveRamps::apply(long k, Scenario* applied) {
  bool wall = false;
  for (int i = 0; i < kChannels; ++i) {
    const unsigned bit = 1u << i;
    if (!(active_ & bit)) continue;
    const Segment& s = seg_[size_t(i)];
    const double t = static_cast<double>(k - s.k0) * h_;
    double v = s.to;
    bool arrived = true;
    if (live_.policy == LivePolicy::kSlew) {
      const double span = std::abs(s.to - s.from), moved = live_.rate * t;
      // Within rounding of the target (1e-12 of the span) is the target: the ramp arrives at the
      // step where rate·t reaches |Δ|, not one later for a last ulp.
      if (moved < span * (1.0 - 1e-12)) {
        v = s.from + std::copysign(moved, s.to - s.from);
        arrived = false;
      }
    } else if (live_.policy == LivePolicy::kFilter) {
      if (t < kFilterEndTaus * live_.tau) {
        // At the event's own step exactly a (b + (a − b) may differ from a by a rounding).
        v = k == s.k0 ? s.from : s.to + (s.from - s.to) * std::exp(-t / live_.tau);
        arrived = false;
      }
    }
    channel(*applied, i) = v;
    if (arrived) active_ &= ~bit;
    if (i >= kFirstWallChannel) wall = true;
  }
  return wall;
}

double LiveRamps::duration(const Scenario& before, const Scenario& after) {
  return duration(before, before, after);
}

double LiveRamps::duration(const Scenario& in_force, const Scenario& before,
                           const Scenario& after) {
  const LiveParams& p = after.live;
  if (p.policy == LivePolicy::kInstant || before.sim.step != after.sim.step) return 0.0;
  double longest = 0.0;
  for (int i = 0; i < kChannels; ++i) {
    if (channel(after, i) == channel(before, i)) continue;  // not changed by this change
    const double delta = std::abs(channel(after, i) - channel(in_force, i));
    if (delta == 0.0) continue;
    longest = std::max(longest,
                       p.policy == LivePolicy::kSlew ? delta / p.rate : kFilterShownTaus * p.tau);
  }
  return longest;
}

namespace {
const char* shortName(const std::string& key) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"impedance.mt", "Mt"}, {"impedance.dt", "Dt"},
      {"impedance.kt", "Kt"}, {"control.kp", "Kp"},
      {"control.kv", "Kv"},   {"wall.ke", "Ke"},
      {"wall.be", "Be"},      {"wall.x", "wall x"},
      {"wall.y", "wall y"},   {"wall.normal_deg", "wall normal"}};
  for (const auto& [k, name] : kNames)
    if (key == k) return name;
  return nullptr;
}

std::string shown(const nlohmann::json& v) {
  if (!v.is_number()) return v.dump();
  std::ostringstream os;
  os.precision(6);
  os << v.get<double>();
  return os.str();
}
}  // namespace

std::string LiveRamps::describe(const Scenario& before, const Scenario& after) {
  std::string out;
  bool ramped = false;
  for (const ParamKey& k : parameterKeys()) {
    const nlohmann::json a = getParameter(before, k), b = getParameter(after, k);
    if (a == b) continue;
    const char* name = shortName(k.key);
    if (!out.empty()) out += ", ";
    out += (name ? name : k.key) + std::string(" ") + shown(a) + " → " + shown(b);
    ramped = ramped || takesPolicy(k.key);
  }
  if (ramped && after.live.policy != LivePolicy::kInstant)
    out += " (" + describeLiveParams(after.live) + ")";
  return out;
}

}  // namespace implab
