// The stability panel: the figures of implab::analyzeStability for the current values, and a
// green/amber/red verdict with its one-line reason; below it the run's passivity (energy.h's
// observer): "Passivity: ok", or "Passivity: non-passive at t = … s" in red once it has fired.
#pragma once

#include <QWidget>

#include "implab/energy.h"
#include "implab/stability.h"

class QLabel;

namespace implab::ui {

class StabilityPanel : public QWidget {
  Q_OBJECT
 public:
  explicit StabilityPanel(QWidget* parent = nullptr);
  void setScenario(const Scenario& sc);
  // The passivity flag of the snapshot shown (the latest, or the scrubbed one).
  void setPassivity(const EnergyFigures& e);
  QString passivityText() const;
  const StabilityReport& report() const { return report_; }
  QString text(const QString& row) const;  // a value cell, by its row name (for tests)

 private:
  StabilityReport report_;
  QLabel* verdict_;
  QLabel* passivity_;
  double passivity_t_ = -2.0;  // the nonpassive_t shown [s]
  QList<QPair<QString, QLabel*>> cells_;
};

}  // namespace implab::ui
