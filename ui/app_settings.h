// Everything remembered between runs, in one place (QSettings behind it): window layout, the
// last scenario, speed, theme, plot window.
#pragma once

#include <QByteArray>
#include <QString>
#include <QStringList>
#include <optional>

#include "implab/scenario.h"

class QWidget;

namespace implab::ui {

class AppSettings {
 public:
  AppSettings();  // organisation "ImpedanceLab", application "impedance-lab"
  QByteArray geometry() const;
  QByteArray windowState() const;
  std::optional<Scenario> lastScenario() const;  // absent, or no longer valid: nothing
  double speed() const;
  bool dark() const;
  double plotWindow() const;
  QString lastFolder() const;
  // The Runs table's columns the user hid, by key (length_s, a parameter key, a metric name).
  QStringList hiddenRunColumns() const;

  void save(const QByteArray& geometry, const QByteArray& state, const Scenario& sc, double speed,
            bool dark, double plot_window);
  void setLastFolder(const QString& folder);
  void setHiddenRunColumns(const QStringList& keys);
};

// A Save dialog for `file_name` that opens in the folder last used for files and remembers the
// folder chosen: every save of the program goes through it. Empty when cancelled.
// confirm_overwrite = false: the caller asks itself (once, about every file it writes).
QString chooseSavePath(QWidget* parent, const QString& title, const QString& file_name,
                       const QString& filter, bool confirm_overwrite = true);

}  // namespace implab::ui
