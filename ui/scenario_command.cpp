#include "scenario_command.h"

#include <QStringList>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <utility>

#include "implab/event.h"

namespace implab::ui {

namespace {
constexpr int kMaxListed = 3;  // more changed parameters than this are counted, not listed

// The names the parameter panel shows; other keys keep their dotted name.
QString shortName(const std::string& key) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"impedance.mt", "Mt"},
      {"impedance.dt", "Dt"},
      {"impedance.kt", "Kt"},
      {"wall.ke", "Ke"},
      {"wall.be", "Be"},
      {"control.kp", "Kp"},
      {"control.kv", "Kv"},
      {"wall.normal_deg", "Wall normal"},
      {"wall.x", "Wall X"},
      {"wall.y", "Wall Y"},
      {"wall.enabled", "Wall"},
      {"impedance.enabled", "Impedance filter"},
      {"wall.rigid", "Rigid wall"},
      {"sim.plant", "Plant"},
  };
  for (const auto& [k, name] : kNames)
    if (key == k) return QString::fromUtf8(name);
  return QString::fromStdString(key);
}

// The key table's ASCII units as the panel writes them.
QString unitText(const ParamKey& k) {
  QString u = QString::fromUtf8(k.unit);
  u.replace("*", "·").replace("^2", "²");
  return u;
}

QString number(double v) { return QString::number(v, 'g', 6); }

QString valueText(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "on" : "off";
  if (v.is_number()) return number(v.get<double>());
  if (v.is_string()) return QString::fromStdString(v.get<std::string>());
  if (v.is_array() && v.size() == 2 && v[0].is_number())
    return QStringLiteral("[%1, %2]").arg(number(v[0].get<double>()), number(v[1].get<double>()));
  return QStringLiteral("(%1 values)").arg(v.size());
}

QString oneChange(const ParamKey& k, const nlohmann::json& from, const nlohmann::json& to) {
  const QString name = shortName(k.key);
  if (k.type == KeyType::kBool) return name + (to.get<bool>() ? " on" : " off");
  if (k.type == KeyType::kPoints) return name + " changed";
  QString s = QStringLiteral("%1 %2 → %3").arg(name, valueText(from), valueText(to));
  const QString unit = unitText(k);
  if (!unit.isEmpty()) s += " " + unit;
  return s;
}

bool onlyKeys(const std::vector<std::string>& keys, std::initializer_list<const char*> allowed) {
  return std::all_of(keys.begin(), keys.end(), [&](const std::string& k) {
    return std::find(allowed.begin(), allowed.end(), k) != allowed.end();
  });
}

bool has(const std::vector<std::string>& keys, const char* key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}
}  // namespace

QString describeChange(const Scenario& before, const Scenario& after, const QString& label) {
  const Event diff = diffEvent(before, after);
  if (diff.set.empty()) return {};
  std::vector<std::string> keys;
  for (const auto& [k, v] : diff.set) keys.push_back(k);

  QString what;
  if (onlyKeys(keys, {"wall.x", "wall.y"})) {
    if (keys.size() == 2)
      what = QStringLiteral("Move wall to (x, y) = (%1, %2) m")
                 .arg(number(after.wall.x), number(after.wall.y));
    else
      what = QStringLiteral("Move wall to %1 = %2 m")
                 .arg(has(keys, "wall.x") ? "x" : "y",
                      number(has(keys, "wall.x") ? after.wall.x : after.wall.y));
  } else if (onlyKeys(keys, {"sim.plant", "wall.rigid"})) {
    what = QStringLiteral("Plant %1 → %2")
               .arg(QString::fromStdString(plantDescription(before)),
                    QString::fromStdString(plantDescription(after)));
  } else if (int(keys.size()) <= kMaxListed) {
    QStringList parts;
    for (const auto& [key, to] : diff.set) {
      const ParamKey* k = findParameterKey(key);
      parts << oneChange(*k, getParameter(before, *k), to);
    }
    what = parts.join(", ");
  } else if (!label.isEmpty()) {
    what = QStringLiteral("%1 parameters").arg(keys.size());
  } else {
    QStringList names;
    for (const std::string& k : keys) names << shortName(k);
    what = QStringLiteral("%1 parameters (%2)").arg(keys.size()).arg(names.join(", "));
  }
  return label.isEmpty() ? what : label + ": " + what;
}

ScenarioCommand::ScenarioCommand(Scenario before, Scenario after, QString label, long gesture,
                                 Apply apply, long k)
    : before_(std::move(before)),
      after_(std::move(after)),
      label_(std::move(label)),
      gesture_(gesture),
      apply_(std::move(apply)),
      k_(k),
      last_k_(k) {
  setText(describeChange(before_, after_, label_));
}

void ScenarioCommand::undo() {
  apply_(before_);
  live_ = false;
}

void ScenarioCommand::redo() {
  if (!live_) apply_(after_);  // the first redo, at push, finds the change already live
  live_ = true;
}

bool ScenarioCommand::mergeWith(const QUndoCommand* other) {
  const auto* o = dynamic_cast<const ScenarioCommand*>(other);
  if (!o || o->gesture_ != gesture_ || gesture_ < 0 || o->label_ != label_) return false;
  after_ = o->after_;
  last_k_ = o->k_;
  const QString text = describeChange(before_, after_, label_);
  setText(text);
  setObsolete(text.isEmpty());  // the drag ended where it began
  return true;
}

}  // namespace implab::ui
