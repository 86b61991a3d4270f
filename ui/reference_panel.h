// The reference curve of the desktop program: a CSV from another tool (Simulink, MuJoCo, a lab
// measurement) loaded by core's reader (implab/reference_curve.h), and the error of the live run
// against it, per column: RMS and maximum of run − reference at the reference's times inside the
// run, the run interpolated linearly between its recorded rows (core's ReferenceComparison, the
// CLI's `run --compare`; the GUI's rows are one per millisecond of sim time).
//
// A strip under the plots: the file, and per column the samples compared, RMS and max [m or N]
// with the time of the max. The figures follow the run, at most every kMinUpdateMs (the rows are
// fed incrementally; a reset or a branch, seen as a changed row, starts the comparison over).
// A file that cannot be used shows the reason here and changes nothing (the previous reference,
// if any, stays).
#pragma once

#include <QElapsedTimer>
#include <QString>
#include <QWidget>
#include <deque>
#include <optional>
#include <vector>

#include "implab/reference_comparison.h"
#include "implab/reference_curve.h"
#include "implab/simulator.h"

class QLabel;
class QPushButton;

namespace implab::ui {

class ReferencePanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kMinUpdateMs = 250;

  explicit ReferencePanel(QWidget* parent = nullptr);

  // File > Load reference curve: by core's names when the header has them (t or time, and one of
  // x, y, fx, fy), else through the mapping dialog. False when refused or cancelled.
  bool loadInteractive(const QString& path);
  // With a given map (empty: core's names). False, with the reason shown, when refused.
  bool load(const QString& path, const ReferenceColumnMap& map = {});
  void clear();

  bool hasReference() const { return comparison_.has_value(); }
  const ReferenceCurve* reference() const;
  // Whether a header names a time column and a data column as core reads them by default.
  static bool hasStandardNames(const std::vector<std::string>& names);

  // The recorded rows of the live run (MainWindow::recorded()): compares the rows since the last
  // call, at most every kMinUpdateMs unless force.
  void compareWith(const std::deque<Snapshot>& rows, bool force = false);
  std::vector<ColumnError> errors() const;
  QString figuresText() const;                  // what the strip shows (plain text)
  QString refusal() const { return refusal_; }  // the last refusal, empty after a good load

 signals:
  void referenceChanged();  // loaded or cleared: reference() is the new curve or nullptr

 private:
  void showFigures();
  void refuse(const QString& why);

  std::optional<ReferenceComparison> comparison_;
  QString file_;
  bool have_fed_ = false;  // the last row fed, to find where to go on (and to notice a branch)
  double fed_t_ = 0.0;
  long fed_step_ = 0;
  Eigen::Vector2d fed_x_ = Eigen::Vector2d::Zero(), fed_f_ = Eigen::Vector2d::Zero();
  QElapsedTimer since_update_;
  QString refusal_;
  QLabel *title_ = nullptr, *figures_ = nullptr, *error_ = nullptr;
  QPushButton* clear_ = nullptr;
};

}  // namespace implab::ui
