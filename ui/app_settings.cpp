#include "app_settings.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QSettings>

#include "implab/scenario_io.h"

namespace implab::ui {

namespace {
QSettings store() { return QSettings("ImpedanceLab", "impedance-lab"); }
}  // namespace

AppSettings::AppSettings() = default;

QByteArray AppSettings::geometry() const { return store().value("window/geometry").toByteArray(); }
QByteArray AppSettings::windowState() const { return store().value("window/state").toByteArray(); }

std::optional<Scenario> AppSettings::lastScenario() const {
  const QString text = store().value("scenario/json").toString();
  if (text.isEmpty()) return std::nullopt;
  try {
    return parseScenario(text.toStdString(), "saved settings");
  } catch (const ScenarioError&) {
    return std::nullopt;  // e.g. written by a version with other keys
  }
}

double AppSettings::speed() const { return store().value("run/speed", 1.0).toDouble(); }
bool AppSettings::dark() const { return store().value("view/dark", false).toBool(); }
double AppSettings::plotWindow() const { return store().value("plots/window", 10.0).toDouble(); }
QString AppSettings::lastFolder() const {
  return store().value("files/folder", QDir::currentPath()).toString();
}

void AppSettings::save(const QByteArray& geometry, const QByteArray& state, const Scenario& sc,
                       double speed, bool dark, double plot_window) {
  QSettings s = store();
  s.setValue("window/geometry", geometry);
  s.setValue("window/state", state);
  s.setValue("scenario/json", QString::fromStdString(scenarioToText(sc)));
  s.setValue("run/speed", speed);
  s.setValue("view/dark", dark);
  s.setValue("plots/window", plot_window);
}

void AppSettings::setLastFolder(const QString& folder) { store().setValue("files/folder", folder); }

QStringList AppSettings::hiddenRunColumns() const {
  return store().value("runs/hidden_columns").toStringList();
}

void AppSettings::setHiddenRunColumns(const QStringList& keys) {
  if (keys.isEmpty())
    store().remove("runs/hidden_columns");
  else
    store().setValue("runs/hidden_columns", keys);
}

QString chooseSavePath(QWidget* parent, const QString& title, const QString& file_name,
                       const QString& filter, bool confirm_overwrite) {
  AppSettings settings;
  const QString path = QFileDialog::getSaveFileName(
      parent, title, settings.lastFolder() + "/" + file_name, filter, nullptr,
      confirm_overwrite ? QFileDialog::Options() : QFileDialog::DontConfirmOverwrite);
  if (!path.isEmpty()) settings.setLastFolder(QFileInfo(path).path());
  return path;
}

}  // namespace implab::ui
