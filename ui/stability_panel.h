// The stability panel: the figures of implab::analyzeStability for the current values, and a
// green/amber/red verdict with its one-line reason.
#pragma once

#include <QWidget>

#include "implab/stability.h"

class QLabel;

namespace implab::ui {

class StabilityPanel : public QWidget {
  Q_OBJECT
 public:
  explicit StabilityPanel(QWidget* parent = nullptr);
  void setScenario(const Scenario& sc);
  const StabilityReport& report() const { return report_; }
  QString text(const QString& row) const;  // a value cell, by its row name (for tests)

 private:
  StabilityReport report_;
  QLabel* verdict_;
  QList<QPair<QString, QLabel*>> cells_;
};

}  // namespace implab::ui
