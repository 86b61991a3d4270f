#include "kept_runs.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "implab/atomic_file.h"
#include "implab/run.h"
#include "implab/scenario_io.h"
#include "implab/simulator.h"
#include "implab/sweep.h"

namespace implab::ui {

namespace {
// The gains by their symbols, as the parameter panel names them.
struct Label {
  const char* key;
  const char* label;
};
// In the order a name lists them (the target impedance first); other keys follow in table order.
constexpr Label kLabels[] = {{"impedance.kt", "Kt"},  {"impedance.dt", "Dt"},
                             {"impedance.mt", "Mt"},  {"wall.ke", "Ke"},
                             {"wall.be", "Be"},       {"control.kp", "Kp"},
                             {"control.kv", "Kv"},    {"impedance.enabled", "filter"},
                             {"wall.enabled", "wall"}};

int rank(const std::string& key) {
  for (size_t i = 0; i < std::size(kLabels); ++i)
    if (key == kLabels[i].key) return int(i);
  return int(std::size(kLabels));
}
}  // namespace

KeptRuns::KeptRuns(QObject* parent)
    : QObject(parent), cancel_(std::make_shared<std::atomic<bool>>(false)) {
  pool_.setMaxThreadCount(1);
}

KeptRuns::~KeptRuns() {
  cancel_->store(true);
  pool_.clear();
  pool_.waitForDone();
}

KeptRun KeptRuns::replay(const Experiment& exp, const std::atomic<bool>* cancel) {
  KeptRun k;
  k.experiment = exp;
  k.final_values = exp.scenario;
  for (const Event& e : exp.events)
    if (e.kind == Event::Kind::kSet) k.final_values = applySet(k.final_values, e);
  k.changes = changesDuring(exp);
  Simulator sim(exp.scenario);  // throws ScenarioError
  auto points = std::make_shared<std::vector<OverlayPoint>>();
  RunOptions opts;
  opts.sample = kRowSeconds;
  opts.events = &exp.events;
  opts.cancel = cancel;
  opts.on_row = [&](const Snapshot& s) {
    // A reset starts the plots over, as the recorder does: the trace is the run since it.
    if (!points->empty() && s.t < points->back().t) points->clear();
    if (points->size() < kMaxPoints)
      points->push_back({s.t, float(s.x(0)), float(s.x(1)), float(s.f.norm())});
  };
  const RunResult r = runToEnd(sim, opts);
  k.metrics = r.metrics;
  k.length_s = r.t_end;  // since the last reset, as the metrics
  k.points = std::move(points);
  return k;
}

std::vector<std::pair<std::string, nlohmann::json>> KeptRuns::differingParameters(
    const Scenario& sc) {
  static const Scenario paper = builtinScenario("paper");
  std::vector<std::pair<std::string, nlohmann::json>> out;
  for (auto& kv : diffEvent(paper, sc).set)
    if (kv.first != "sim.duration") out.push_back(std::move(kv));
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
  return out;
}

QString KeptRuns::shortLabel(const std::string& key) {
  for (const Label& l : kLabels)
    if (key == l.key) return QString::fromLatin1(l.label);
  return QString::fromStdString(key);
}

QString KeptRuns::valueText(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? QStringLiteral("on") : QStringLiteral("off");
  if (v.is_number()) return QString::number(v.get<double>(), 'g', 4);
  if (v.is_string()) return QString::fromStdString(v.get<std::string>());
  if (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number()) {
    if (v[0].get<double>() == v[1].get<double>()) return valueText(v[0]);
    return QStringLiteral("(%1, %2)").arg(valueText(v[0]), valueText(v[1]));
  }
  return QString::fromStdString(v.dump());
}

std::vector<ParameterChange> KeptRuns::changesDuring(const Experiment& exp) {
  const double h = exp.scenario.sim.step;  // sim.step is never an event
  const int decimals = stepDecimals(h);
  long start = 0;  // the run's first step: its last reset's
  for (const Event& e : exp.events)
    if (e.kind == Event::Kind::kReset) start = std::max(start, e.step);
  std::vector<ParameterChange> out;
  Scenario sc = exp.scenario;
  for (const Event& e : exp.events) {
    if (e.kind != Event::Kind::kSet) continue;
    const Scenario next = applySet(sc, e);
    if (e.step > start) {  // at the start it is the run's initial value
      double t = double(e.step - start) * h;
      if (decimals >= 0) t = onDecimalGrid(t, decimals);
      for (const auto& kv : e.set) {
        const ParamKey* k = findParameterKey(kv.first);
        if (!k) continue;
        nlohmann::json from = getParameter(sc, *k), to = getParameter(next, *k);
        if (from != to) out.push_back({t, kv.first, std::move(from), std::move(to)});
      }
    }
    sc = next;
  }
  return out;
}

QString KeptRuns::changeText(const ParameterChange& c) {
  return QStringLiteral("%1 %2→%3 @%4 s")
      .arg(shortLabel(c.key), valueText(c.from), valueText(c.to), QString::number(c.t, 'f', 2));
}

QString KeptRuns::changesOf(const KeptRun& run, const std::string& key) {
  QStringList lines;
  for (const ParameterChange& c : run.changes)
    if (c.key == key)
      lines << QStringLiteral("%1 → %2 at %3 s")
                   .arg(valueText(c.from), valueText(c.to), QString::number(c.t, 'g', 10));
  return lines.join('\n');
}

QString KeptRuns::defaultName(const Scenario& final_values,
                              const std::vector<ParameterChange>& changes) {
  auto changed = [&](const std::string& key) {
    return std::any_of(changes.begin(), changes.end(),
                       [&](const ParameterChange& c) { return c.key == key; });
  };
  QStringList parts;
  for (const auto& [key, value] : differingParameters(final_values))
    if (!changed(key)) parts << shortLabel(key) + "=" + valueText(value);
  // Each parameter changed during the run once, from its start to its end value: two runs kept
  // from one session differ by where they ended, where a name of the first change alone (with a
  // drag's first intermediate value) was the same for both. A single change keeps its time.
  std::vector<std::string> keys;
  for (const ParameterChange& c : changes)
    if (std::find(keys.begin(), keys.end(), c.key) == keys.end()) keys.push_back(c.key);
  std::stable_sort(keys.begin(), keys.end(),
                   [](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
  for (const std::string& key : keys) {
    const auto of_key = [&](const ParameterChange& c) { return c.key == key; };
    const auto first = std::find_if(changes.begin(), changes.end(), of_key);
    const auto count = std::count_if(changes.begin(), changes.end(), of_key);
    const ParamKey* k = findParameterKey(key);
    const nlohmann::json end = k ? getParameter(final_values, *k) : first->to;
    if (count == 1)
      parts << changeText(*first);
    else
      parts << QStringLiteral("%1 %2→%3%4")
                   .arg(shortLabel(key), valueText(first->from),
                        end == first->from ? QStringLiteral("…→") : QString(), valueText(end));
  }
  if (changes.size() > keys.size()) parts << QStringLiteral("(%1 changes)").arg(changes.size());
  return parts.isEmpty() ? QStringLiteral("paper") : parts.join(' ');
}

QColor KeptRuns::paletteColour(int index) {
  // Okabe & Ito (2008), distinguishable with every common colour-vision deficiency; the hues
  // least like the live run's (navy X, blue desired, orange modified, red fx, teal fy) first.
  static const QColor kOkabeIto[] = {QColor("#CC79A7"), QColor("#56B4E9"), QColor("#E69F00"),
                                     QColor("#009E73"), QColor("#0072B2"), QColor("#D55E00"),
                                     QColor("#F0E442"), QColor("#000000")};
  return kOkabeIto[index % int(std::size(kOkabeIto))];
}

void KeptRuns::keep(const Experiment& exp, const QString& name) {
  ++pending_;
  emit pendingChanged(pending_);
  const long generation = generation_;
  std::shared_ptr<std::atomic<bool>> cancel = cancel_;
  pool_.start([this, exp, name, generation, cancel] {
    std::optional<KeptRun> run;
    QString error;
    try {
      run = replay(exp, cancel.get());
    } catch (const ScenarioError& e) {
      error = QString::fromStdString(e.what());
    }
    if (cancel->load()) return;
    QMetaObject::invokeMethod(
        this,
        [this, run = std::move(run), error, name, generation]() mutable {
          --pending_;
          emit pendingChanged(pending_);
          if (generation != generation_) return;  // cleared meanwhile
          if (!run) {
            emit failed(tr("Cannot keep the run: %1").arg(error));
            return;
          }
          run->id = next_id_++;
          run->name = name.isEmpty() ? defaultName(run->final_values, run->changes) : name;
          run->colour = paletteColour(next_colour_++);
          runs_.push_back(std::move(*run));
          emit changed();
        },
        Qt::QueuedConnection);
  });
}

const KeptRun* KeptRuns::find(int id) const {
  for (const KeptRun& r : runs_)
    if (r.id == id) return &r;
  return nullptr;
}

void KeptRuns::remove(int id) {
  const auto it =
      std::find_if(runs_.begin(), runs_.end(), [id](const KeptRun& r) { return r.id == id; });
  if (it == runs_.end()) return;
  runs_.erase(it);
  emit changed();
}

void KeptRuns::rename(int id, const QString& name) {
  for (KeptRun& r : runs_)
    if (r.id == id && r.name != name && !name.trimmed().isEmpty()) {
      r.name = name.trimmed();
      emit changed();
    }
}

void KeptRuns::setVisible(int id, bool visible) {
  for (KeptRun& r : runs_)
    if (r.id == id && r.visible != visible) {
      r.visible = visible;
      emit visibilityChanged(id, visible);
    }
}

void KeptRuns::clear() {
  ++generation_;
  runs_.clear();
  next_colour_ = 0;
  emit changed();
}

std::vector<std::string> KeptRuns::parameterColumns() const {
  std::vector<std::string> used;
  auto use = [&](const std::string& key) {
    if (std::find(used.begin(), used.end(), key) == used.end()) used.push_back(key);
  };
  for (const KeptRun& r : runs_) {
    for (const auto& kv : differingParameters(r.final_values)) use(kv.first);
    for (const ParameterChange& c : r.changes) use(c.key);  // back at the paper's value, maybe
  }
  std::vector<std::string> out;  // in the order of the names
  for (const ParamKey& k : parameterKeys())
    if (std::find(used.begin(), used.end(), k.key) != used.end()) out.push_back(k.key);
  std::stable_sort(out.begin(), out.end(),
                   [](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
  return out;
}

const std::vector<std::string>& KeptRuns::metricColumns() {
  static const std::vector<std::string> kColumns = {
      "peak_force_n",   "impact_peak_n", "overshoot_n",      "settling_time_s",
      "contact_losses", "final_error_n", "max_penetration_m"};
  return kColumns;
}

std::vector<OverlayTrace> KeptRuns::traces() const {
  std::vector<OverlayTrace> out;
  for (const KeptRun& r : runs_) out.push_back({r.id, r.name, r.colour, r.visible, r.points});
  return out;
}

std::string KeptRuns::csv() const {
  const std::vector<std::string> params = parameterColumns();
  std::string out = "name,status,length_s";
  for (const std::string& k : params) out.append(",").append(k);
  for (const std::string& m : metricColumns()) out.append(",").append(m);
  out += '\n';
  for (const KeptRun& r : runs_) {
    out += sweepValueText(nlohmann::json(r.name.toStdString()));
    out += ',';
    out += runStatusName(r.metrics.status);
    out.append(",").append(sweepValueText(nlohmann::json(r.length_s)));
    for (const std::string& k : params)
      out.append(",").append(sweepValueText(getParameter(r.final_values, *findParameterKey(k))));
    for (const std::string& m : metricColumns()) {
      out += ',';
      const double v = metricValue(r.metrics, m).value_or(NAN);
      if (!std::isnan(v)) out += sweepValueText(nlohmann::json(v));
    }
    out += '\n';
  }
  return out;
}

void KeptRuns::writeCsv(const std::string& path) const { writeFileAtomically(path, csv()); }

nlohmann::ordered_json KeptRuns::toJson(const Scenario& base) const {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const KeptRun& r : runs_)
    a.push_back(keptRunToJson({r.name.toStdString(), r.experiment}, base));
  return a;
}

}  // namespace implab::ui
