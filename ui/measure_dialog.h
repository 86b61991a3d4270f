// Tools > Measure impedance…: core's measurement (impedance_measurement.h) of the impedance the
// closed loop achieves, on the running scenario's current values, from the desktop program. The
// probe's settings are the CLI's (`impedance-lab-cli measure`): axis, chirp (0.1–50 Hz by default)
// or step, amplitude, sweep, band, tail, Bode points. The measurement runs on its own thread (a
// copy of the scenario: the live run goes on) with a progress bar and Cancel; then the Bode plot
// (bode_figure.h) and M̂, D̂, K̂, r² beside Mt, Dt, Kt. Export writes what `measure --out FILE.csv
// --plot FILE.png` writes: the CSV and its JSON record through core's writeMeasurement, and the
// figure.
#pragma once

#include <QDialog>
#include <functional>
#include <memory>
#include <optional>
#include <thread>

#include "implab/impedance_measurement.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;
class QVBoxLayout;

namespace implab::ui {

class MeasureDialog : public QDialog {
  Q_OBJECT
 public:
  // `current` gives the scenario to measure, read when a measurement starts (the running values);
  // `keep`, the scenario file the program opened or saved, which Export never replaces.
  explicit MeasureDialog(std::function<Scenario()> current, QWidget* parent = nullptr,
                         std::function<QString()> keep = {});
  ~MeasureDialog() override;  // cancels a running measurement and waits for its thread

  // The probe's settings from the fields, and back.
  MeasureOptions options() const;
  void setOptions(const MeasureOptions& o);

  void start();   // Measure: a new measurement (nothing while one runs)
  void cancel();  // Cancel: the running measurement stops at its next check (~1 % of the record)
  bool running() const { return bool(job_); }
  // The last finished measurement (not a cancelled or failed one).
  const std::optional<ImpedanceMeasurement>& result() const { return result_; }
  QString statusText() const;
  double progress() const;  // 0..1 of the running or last measurement
  // What exportTo(csv_path) writes, in its order: FILE.json beside a regular file (the record),
  // FILE.csv, FILE.png (the Bode plot).
  static QStringList exportFiles(const QString& csv_path);
  // Writes those files; returns their paths. Throws std::runtime_error (nothing to export, or a
  // file cannot be written).
  QStringList exportTo(const QString& csv_path);
  // Export…'s writing: asks before it replaces any of those files and refuses the scenario file
  // (confirmExport, as File ▸ Export); the outcome in the status line. True when written.
  bool exportInteractive(const QString& csv_path);

 signals:
  void finished(bool ok);  // a measurement ended: ok with a result, else cancelled or failed

 private:
  struct Job;
  void poll();
  void finish();
  void showResult();
  void exportDialog();
  void updateEnabled();

  std::function<Scenario()> current_;
  std::function<QString()> keep_;
  std::shared_ptr<Job> job_;
  std::thread thread_;
  std::optional<ImpedanceMeasurement> result_;
  double last_progress_ = 0.0;
  QComboBox *axis_, *probe_;
  QDoubleSpinBox *amplitude_, *sweep_, *f0_, *f1_, *tail_;
  QCheckBox* tail_auto_;
  QSpinBox* points_;
  QPushButton *measure_, *cancel_, *export_;
  QProgressBar* bar_;
  QLabel* status_;
  QGridLayout* fit_grid_;
  QList<QLabel*> fit_cells_;  // fitted, target, deviation per row (mass, damping, stiffness)
  QLabel* r2_;
  QVBoxLayout* plot_box_;
  QWidget* plot_ = nullptr;
  QTimer* timer_;
};

}  // namespace implab::ui
