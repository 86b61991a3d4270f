// The sweep panel: choose two parameters (any numeric key a live change can set, so not sim.step or
// sim.duration; Kt × Ke by default), their ranges (linear or log) and resolution (24 × 24), the
// duration and the metric; Run sweep maps the metric in the background (SweepJob: cores − 1 workers
// at lower priority, so the live run keeps real time) while cells fill in, with progress and
// Cancel. Hover a cell for its parameters and metrics; click it to load that point into the live
// simulation (pointChosen, applied as the sliders' changes are); the live point is marked and
// follows the sliders. The theory's lines (in-contact ζ = 1, inner-loop radius = 1) are drawn over
// the map. Export as PNG, SVG or the CLI's sweep CSV.
#pragma once

#include <QWidget>
#include <memory>
#include <vector>

#include "implab/scenario.h"
#include "implab/sweep.h"

class QComboBox;
class QDoubleSpinBox;
class QElapsedTimer;
class QGridLayout;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;

namespace implab {
class SweepJob;
}

namespace implab::ui {

class SweepMapView;

class SweepPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SweepPanel(QWidget* parent = nullptr);
  ~SweepPanel() override;

  // The live scenario: the base of the next sweep, and the live point on the map.
  void setLiveScenario(const Scenario& sc);

  // Starts a sweep from the controls; false (with the reason shown) when the spec is refused.
  bool startSweep();
  void cancelSweep();
  bool running() const;
  // Pulls finished rows into the map (the panel's timer calls it; tests may too).
  void poll();

  // For tests and scripting: the controls, the map and the rows so far (indexed by run).
  struct AxisControls {
    QComboBox* key;
    QLineEdit *start, *stop;
    QLabel* unit;
    QComboBox* scale;  // linear, log
    QSpinBox* count;
  };
  const AxisControls& xControls() const { return x_; }
  const AxisControls& yControls() const { return y_; }
  QDoubleSpinBox* duration() const { return duration_; }
  QComboBox* metric() const { return metric_; }
  SweepMapView* map() const { return map_; }
  const std::vector<std::optional<SweepRow>>& rows() const { return rows_; }
  const SweepSpec* spec() const { return spec_.get(); }
  // The scenario of a map cell (the live scenario with the cell's values), as a click loads it.
  std::optional<Scenario> cellScenario(int ix, int iy) const;

  // The map's runs finished so far (rows()), of runsTotal(); both 0 before the first sweep.
  long runsDone() const;
  long runsTotal() const { return long(rows_.size()); }

  void exportFigure(const QString& path);  // .png or .svg; throws std::runtime_error
  // The CLI's columns, the finished rows in run order (all of them: the CLI's bytes); throws
  // std::runtime_error. Returns the rows written.
  long exportCsv(const QString& path);
  // Export CSV… once the file is chosen. A sweep cancelled, failed or still running asks first,
  // with its numbers ("The sweep was cancelled after 1024 of 1600 runs: export the 1024 finished
  // rows to 'FILE'?"), and the status line then says "exported 1024 of 1600 runs to FILE"; a
  // complete one is written as exportCsv writes it. Returns whether the file was written (a
  // failure shows in a message box).
  bool exportCsvInteractive(const QString& path);
  // Export PNG… or SVG… once the file is chosen: the same question first, for the map of the
  // finished runs.
  bool exportFigureInteractive(const QString& path);

 signals:
  void pointChosen(const implab::Scenario& sc);

 private:
  AxisControls buildAxis(const QString& title, bool optional, QGridLayout* grid, int row);
  void keyChosen(AxisControls& a);
  std::string gridSpec(const AxisControls& a) const;  // e.g. "impedance.kt=log:10:1000:24"
  void showError(const QString& text);
  void recolour();
  void showCell(int ix, int iy);
  void hover(int ix, int iy);
  void exportDialog(const QString& filter, const QString& suffix);
  bool confirmIncomplete(const QString& path, long done, const QString& what);
  void sayExported(const QString& path, long done);
  void requireSweep() const;              // throws std::runtime_error before the first sweep
  std::string csvText(long* rows) const;  // exportCsv's bytes and their row count
  void updateLive();

  Scenario live_;
  AxisControls x_{}, y_{};
  QDoubleSpinBox* duration_ = nullptr;
  QComboBox* metric_ = nullptr;
  QPushButton *run_ = nullptr, *cancel_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel *status_ = nullptr, *error_ = nullptr;
  SweepMapView* map_ = nullptr;
  QTimer* timer_ = nullptr;
  std::unique_ptr<QElapsedTimer> clock_;
  std::unique_ptr<SweepSpec> spec_;  // of the map shown
  std::unique_ptr<SweepJob> job_;
  std::vector<std::optional<SweepRow>> rows_;
  int nx_ = 0, ny_ = 0;
  bool cancelled_ = false, failed_ = false;  // how the map's sweep ended, once it has
};

}  // namespace implab::ui
