// The sweep's specification: --grid specs, the run index → point mapping, the portable PRNG.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "implab/sweep.h"

namespace implab {

namespace {

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return std::string(s.substr(b, e - b));
}

[[noreturn]] void bad(const std::string& spec, const std::string& what) {
  throw ScenarioError("grid", "--grid '" + spec + "': " + what);
}

// A finite number that is the whole text (no trailing characters).
bool parseDouble(const std::string& t, double* out) {
  if (t.empty()) return false;
  const char* b = t.data();
  const char* e = b + t.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, *out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*out);
}

// A listed value: a JSON number (or true/false), else the word as a string.
nlohmann::json listedValue(const std::string& t) {
  double d;
  if (parseDouble(t, &d)) {
    // Integers stay integers in JSON (the record reads better), doubles otherwise.
    const nlohmann::json j = nlohmann::json::parse(t, nullptr, false);
    if (!j.is_discarded() && j.is_number()) return j;
    return d;
  }
  return commandLineValue(t);  // true, false, nan and inf as --set takes them; words as text
}

bool numericKey(const ParamKey& k) {
  return k.type == KeyType::kNumber || k.type == KeyType::kAxes;
}

// setParameter on a copy: the value within the key's range, or a ScenarioError naming it.
void checkValue(const std::string& spec, const Scenario& base, const std::string& key,
                const std::string& part, const nlohmann::json& v) {
  Scenario probe = base;
  try {
    setParameter(probe, key, v);
  } catch (const ScenarioError& e) {
    bad(spec, part + ": " + e.what());
  }
}

}  // namespace

long SweepAxis::size() const {
  return kind == AxisKind::kList ? static_cast<long>(values.size()) : count;
}

// A grid point as a user would type it: to 15 significant digits, so that the round values of a
// grid come out as typed (log:1:1000:4 gives 10 and 100, not 9.999999999999998 and
// 99.99999999999997; -0.3:0.3:7 gives 0.1, not 0.09999999999999998), and a point that is zero
// but for rounding (below 1e-12 of the range's ends) is 0. A row's value then reproduces its run
// when typed into --set. Decimal text both ways, so the same on every platform.
namespace {
double typedGridPoint(double v, double scale) {
  if (std::abs(v) < 1e-12 * scale) return 0.0;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 15);
  double out = v;
  std::from_chars(buf, r.ptr, out);
  return out;
}
}  // namespace

nlohmann::json SweepAxis::value(long i) const {
  if (kind == AxisKind::kList) return values.at(static_cast<size_t>(i));
  if (count == 1 || i == 0) return start;
  if (i == count - 1) return stop;  // the end exact, not start + (stop − start)·1
  const double f = static_cast<double>(i) / static_cast<double>(count - 1);
  const double scale = std::max(std::abs(start), std::abs(stop));
  if (kind == AxisKind::kLinear) return typedGridPoint(start + (stop - start) * f, scale);
  return typedGridPoint(start * std::pow(stop / start, f), scale);
}

nlohmann::json SweepAxis::draw(double u) const {
  if (kind == AxisKind::kList) {
    const auto n = values.size();
    auto i = static_cast<size_t>(u * static_cast<double>(n));  // u < 1: i < n
    if (i >= n) i = n - 1;
    return values[i];
  }
  if (kind == AxisKind::kLinear) return start + (stop - start) * u;
  return start * std::pow(stop / start, u);
}

nlohmann::ordered_json SweepAxis::toJson() const {
  nlohmann::ordered_json j;
  j["key"] = key;
  j["kind"] = kind == AxisKind::kLinear ? "linear" : kind == AxisKind::kLog ? "log" : "list";
  if (kind == AxisKind::kList) {
    j["values"] = nlohmann::ordered_json::array();
    for (const auto& v : values) j["values"].push_back(nlohmann::ordered_json::parse(v.dump()));
  } else {
    j["start"] = start;
    j["stop"] = stop;
    j["count"] = count;
  }
  j["spec"] = spec;
  return j;
}

SweepAxis parseGridSpec(std::string_view text, const Scenario& base) {
  const std::string spec(text);
  SweepAxis a;
  a.spec = spec;
  const auto eq = spec.find('=');
  if (eq == std::string::npos)
    bad(spec, "needs KEY=START:STOP:COUNT, KEY=log:START:STOP:COUNT or KEY=[V1,V2,...]");
  a.key = trim(std::string_view(spec).substr(0, eq));
  const std::string rhs = trim(std::string_view(spec).substr(eq + 1));
  const ParamKey* k = findParameterKey(a.key);
  if (!k) {
    Scenario probe = base;
    try {
      setParameter(probe, a.key, 0.0);  // throws the unknown-key message with a suggestion
    } catch (const ScenarioError& e) {
      bad(spec, std::string("key: ") + e.what());
    }
    bad(spec, "key: unknown key '" + a.key + "'");
  }
  if (k->type == KeyType::kPoints)
    bad(spec, "key: '" + a.key + "' is a list of points and cannot be swept");

  if (!rhs.empty() && rhs.front() == '[') {
    if (rhs.back() != ']') bad(spec, "a list needs a closing ']'");
    a.kind = AxisKind::kList;
    const std::string inner = rhs.substr(1, rhs.size() - 2);
    size_t pos = 0;
    while (true) {
      const size_t comma = inner.find(',', pos);
      const std::string item = trim(std::string_view(inner).substr(
          pos, comma == std::string::npos ? std::string::npos : comma - pos));
      if (item.empty()) bad(spec, "an empty value in the list");
      const nlohmann::json v = listedValue(item);
      checkValue(spec, base, a.key, "value '" + item + "'", v);
      a.values.push_back(v);
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    return a;
  }

  // START:STOP:COUNT or log:START:STOP:COUNT
  std::vector<std::string> parts;
  size_t pos = 0;
  while (true) {
    const size_t c = rhs.find(':', pos);
    parts.push_back(trim(std::string_view(rhs).substr(pos, c == std::string::npos ? c : c - pos)));
    if (c == std::string::npos) break;
    pos = c + 1;
  }
  if (!parts.empty() && parts[0] == "log") {
    a.kind = AxisKind::kLog;
    parts.erase(parts.begin());
  }
  if (parts.size() != 3)
    bad(spec, "needs KEY=START:STOP:COUNT, KEY=log:START:STOP:COUNT or KEY=[V1,V2,...]");
  if (!numericKey(*k))
    bad(spec, "key: '" + a.key + "' is not numeric (" + describeRange(*k) +
                  "); list its values instead, e.g. " + a.key + "=[...]");
  if (!parseDouble(parts[0], &a.start)) bad(spec, "START = '" + parts[0] + "' is not a number");
  if (!parseDouble(parts[1], &a.stop)) bad(spec, "STOP = '" + parts[1] + "' is not a number");
  double count = 0;
  if (!parseDouble(parts[2], &count) || count != std::floor(count))
    bad(spec, "COUNT = '" + parts[2] + "' is not a whole number");
  if (count < 1) bad(spec, "COUNT = " + parts[2] + " must be at least 1");
  if (count > 1e9) bad(spec, "COUNT = " + parts[2] + " is more than 1e9 values");
  a.count = static_cast<long>(count);
  if (a.kind == AxisKind::kLog && a.start <= 0)
    bad(spec, "START = " + parts[0] + ": log needs START > 0");
  if (a.kind == AxisKind::kLog && a.stop <= 0)
    bad(spec, "STOP = " + parts[1] + ": log needs STOP > 0");
  if (a.stop < a.start) bad(spec, "STOP = " + parts[1] + " is less than START = " + parts[0]);
  checkValue(spec, base, a.key, "START", listedValue(parts[0]));  // shown as typed
  checkValue(spec, base, a.key, "STOP", listedValue(parts[1]));
  return a;
}

void parseShard(std::string_view text, long* k, long* n) {
  const std::string t(text);
  const auto slash = t.find('/');
  auto fail = [&] {
    throw ScenarioError("shard",
                        "--shard = '" + t + "' must be K/N with whole numbers 1 <= K <= N");
  };
  if (slash == std::string::npos) fail();
  const std::string ks = t.substr(0, slash), ns = t.substr(slash + 1);
  long kv = 0, nv = 0;
  auto r1 = std::from_chars(ks.data(), ks.data() + ks.size(), kv);
  auto r2 = std::from_chars(ns.data(), ns.data() + ns.size(), nv);
  if (ks.empty() || ns.empty() || r1.ec != std::errc() || r1.ptr != ks.data() + ks.size() ||
      r2.ec != std::errc() || r2.ptr != ns.data() + ns.size() || kv < 1 || nv < 1 || kv > nv)
    fail();
  *k = kv;
  *n = nv;
}

void validateSweep(const SweepSpec& spec) {
  if (spec.axes.empty()) throw ScenarioError("grid", "a sweep needs at least one --grid KEY=...");
  for (size_t i = 0; i < spec.axes.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (spec.axes[i].key == spec.axes[j].key)
        throw ScenarioError("grid", "--grid '" + spec.axes[i].spec + "': key '" + spec.axes[i].key +
                                        "' is swept twice");
  if (spec.random && *spec.random < 1)
    throw ScenarioError("random",
                        "--random = " + std::to_string(*spec.random) + " must be at least 1");
  if (spec.random && *spec.random > (1L << 40))
    throw ScenarioError("random",
                        "--random = " + std::to_string(*spec.random) + " is more than 2^40 runs");
  if (spec.shard_k < 1 || spec.shard_n < 1 || spec.shard_k > spec.shard_n)
    throw ScenarioError("shard", "--shard must be K/N with 1 <= K <= N");
  if (!spec.random) {
    double product = 1;
    for (const auto& a : spec.axes) product *= static_cast<double>(a.size());
    if (product > 9007199254740992.0)  // 2^53
      throw ScenarioError("grid", "the grid's product has more than 2^53 runs");
  }
}

long sweepRunCount(const SweepSpec& spec) {
  if (spec.random) return *spec.random;
  long n = 1;
  for (const auto& a : spec.axes) n *= a.size();
  return n;
}

std::uint64_t splitmix64At(std::uint64_t seed, std::uint64_t i) {
  // splitmix64 (Steele, Lea, Flood 2014): state += γ, then the mix; the i-th output uses state
  // seed + (i + 1)·γ, so any output is reached without stepping through the ones before.
  std::uint64_t z = seed + (i + 1) * 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double unitInterval(std::uint64_t u) {
  return static_cast<double>(u >> 11) * 0x1.0p-53;  // the top 53 bits: exact, in [0, 1)
}

std::vector<nlohmann::json> sweepPoint(const SweepSpec& spec, long run) {
  const size_t na = spec.axes.size();
  std::vector<nlohmann::json> v(na);
  if (spec.random) {
    for (size_t a = 0; a < na; ++a) {
      const std::uint64_t i = static_cast<std::uint64_t>(run) * na + a;
      v[a] = spec.axes[a].draw(unitInterval(splitmix64At(spec.seed, i)));
    }
    return v;
  }
  long rest = run;
  for (size_t a = na; a-- > 0;) {  // the last axis varies fastest
    const long n = spec.axes[a].size();
    v[a] = spec.axes[a].value(rest % n);
    rest /= n;
  }
  return v;
}

Scenario sweepScenario(const SweepSpec& spec, const std::vector<nlohmann::json>& values) {
  Scenario sc = spec.base;
  for (size_t a = 0; a < spec.axes.size(); ++a) setParameter(sc, spec.axes[a].key, values[a]);
  validate(sc);
  return sc;
}

long sweepSelectedCount(const SweepSpec& spec, long begin, long end) {
  const long total = sweepRunCount(spec);
  if (end < 0 || end > total) end = total;
  if (begin < 0) begin = 0;
  if (begin >= end) return 0;
  // Indices r = (K − 1) + j·N in [begin, end): j from ceil((begin − K + 1)/N) to below that of end.
  const long off = spec.shard_k - 1, n = spec.shard_n;
  auto firstJ = [&](long r) { return r <= off ? 0 : (r - off + n - 1) / n; };
  return firstJ(end) - firstJ(begin);
}

std::vector<long> sweepSelection(const SweepSpec& spec, long begin, long end) {
  const long total = sweepRunCount(spec);
  if (end < 0 || end > total) end = total;
  std::vector<long> out;
  for (long r = std::max(0L, begin); r < end; ++r)
    if (r % spec.shard_n == spec.shard_k - 1) out.push_back(r);
  return out;
}

}  // namespace implab
