// The energy strip plot (Qt Charts): the energy account of the run (core's energy.h) against
// time, beside the other plots and on the same time window.
//   Arm           ΔE = T + V − (T₀ + V₀) of the arm, the work of the joint torques W_u = ∫uᵀθ̇ dt,
//                 the work through the contact W_f = ∫fᵀẊ dt and the running balance
//                 B = ΔE − W_u + W_f (zero up to the integrator's error) [J]
//   Stored, lost  ½ Σ Kt e² in the target spring, ½ Ke δ² in the wall, the energy dissipated in
//                 Dt and in Be so far [J]
//   Contact power fᵀẊ [W]
// When the passivity observer fires (EnergyFigures::nonpassive_t ≥ 0), a red vertical line at that
// time in every chart, a shaded band over the steps where the condition fails, and a label.
//
// Follows the plot panel's conventions (plot_panel.h): samples arrive in batches (append), the
// charts are redrawn by refresh() with one replace() per series over a min/max-decimated window
// (about two points per pixel column; each drawn point is a sample's value, in float), a scrolling
// window of the last N seconds or the whole run, zoom while paused, a cursor at the scrubbed
// position. The main window keeps the window in step with the plot panel's (windowChanged).
#pragma once

#include <QWidget>
#include <deque>
#include <optional>
#include <vector>

#include "implab/sim_runner.h"
#include "plot_buffers.h"

class QAreaSeries;
class QChart;
class QChartView;
class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineSeries;

namespace implab::ui {

class TimeWindowBar;

class EnergyPlot : public QWidget {
  Q_OBJECT
 public:
  static constexpr double kRecentSeconds = 120.0;
  static constexpr size_t kMaxWholeRunPoints = 100000;  // a whole run's view needs ~600 columns

  // What a curve shows, for tests and the legend (the series' names are the labels).
  enum class Curve {
    kArm,           // ΔE = T + V − (T₀ + V₀) [J]
    kWorkU,         // W_u [J]
    kWorkContact,   // W_f [J]
    kBalance,       // B [J]
    kTargetSpring,  // ½ Σ Kt e² [J]
    kWallSpring,    // ½ Ke δ² [J]
    kDissipatedDt,  // [J]
    kDissipatedBe,  // [J]
    kContactPower,  // fᵀẊ [W]
  };
  static constexpr int kCurves = 9;

  explicit EnergyPlot(QWidget* parent = nullptr);

  void append(const std::vector<RunnerSample>& samples);
  void clear();
  // A branch of the timeline at t: the points after it become the previous branch (replacing
  // any), drawn dashed in the curves' colours until cleared, as in the plot panel.
  void branchAt(double t);
  void clearPreviousBranch();
  bool hasPreviousBranch() const { return !buffers_.previous.empty(); }
  QLineSeries* previousSeries(Curve c) const { return previous_series_[int(c)]; }
  void setCursor(const std::optional<Snapshot>& at);
  QString cursorText() const;  // the read-out at the cursor; empty without one
  // What the window bar says of the curves the legends do not name ("dashed: the previous
  // branch"); empty when nothing.
  QString legendNote() const;
  void refresh();  // every chart
  // One chart per call, in turn (as the plot panel's): each updates at a third of the frame rate
  // and a frame stays cheap. Returns the chart's view.
  QChartView* refreshNext();
  void setPaused(bool paused);
  void setWholeRun(bool whole);
  void setWindowSeconds(double s);
  double windowSeconds() const { return window_s_; }
  bool wholeRun() const { return whole_run_; }
  void setDark(bool dark);

  QLineSeries* series(Curve c) const { return series_[int(c)]; }
  // The value a curve shows for a snapshot (ΔE needs the run's T₀ + V₀, from its first sample).
  double value(Curve c, const Snapshot& s) const;
  // The passivity flag as shown: the time of the marked line, nullopt when none.
  std::optional<double> flagTime() const { return flag_t_; }
  QString flagText() const;
  QLineSeries* flagLine() const { return flag_lines_.front(); }
  QList<QChartView*> views() const { return views_; }
  void renderTo(QPainter* painter, const QRectF& target);

 signals:
  void windowChanged(double seconds, bool whole);

 private:
  struct Point {  // 48 bytes: the plot keeps 120 s at 1 kHz and the whole run at a coarser rate
    double t;
    float v[kCurves];  // the curves' values in float, as the plot panel's (7 digits on screen)
    bool nonpassive;
  };
  void addChart(const QString& title, const QString& y_title, const QList<int>& curves);
  void refreshCharts(int only);  // −1: all
  void refillZoomed(int chart);  // after the user zoomed, panned or reset chart
  void fill(const std::deque<Point>& pts, double t0, double t1, int only, bool keep_axes = false);
  struct Span {
    double a, b;
  };
  // The points of pts in [t0, t1] for the wanted curves, min/max per bucket, into out[i], with
  // each curve's range widened into lo[i], hi[i] and (when flagged) the non-passive spans.
  static void bucket(const std::deque<Point>& pts, double t0, double t1, const bool* wanted,
                     QList<QPointF>* out, double* lo, double* hi, std::vector<Span>* flagged);
  void updateFlag();
  void hidePreviousMarkers();

  PlotBuffers<Point> buffers_;
  double initial_energy_ = 0.0;  // T₀ + V₀ of the run [J]
  bool have_initial_ = false;
  std::optional<double> flag_t_;  // [s]
  std::optional<Snapshot> cursor_;
  double window_s_ = 10.0;
  int next_chart_ = 0;
  bool whole_run_ = false, paused_ = false, dark_ = false;
  QLineSeries* series_[kCurves] = {};
  QLineSeries* previous_series_[kCurves] = {};  // dashed, no legend entry of their own
  QList<QChart*> charts_;
  QList<QChartView*> views_;
  QList<QList<int>> chart_curves_;
  QList<QLineSeries*> flag_lines_, cursor_lines_;  // one per chart
  QList<QAreaSeries*> flag_bands_;                 // one per chart
  QLabel* flag_label_ = nullptr;
  TimeWindowBar* window_bar_ = nullptr;
};

}  // namespace implab::ui
