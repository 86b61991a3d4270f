// Live plots (Qt Charts): X and Y of the end effector, desired and modified; the contact force
// fx, fy, with the predicted steady-state force Kt·Ke/(Kt+Ke)·δref dashed (δref: how far Pd is
// inside the wall) and the ghost's force dashed. A scrolling window of the last N seconds or the
// whole run. While paused, drag a rectangle to zoom, wheel to zoom, right-click to reset.
//
// Points arrive in batches (append) and the charts are redrawn once per frame (refresh) with one
// replace() per series over a min/max-decimated window, so peaks survive and no signal is sent
// per physics step. Buffers are bounded: the last kRecentSeconds at full rate, the whole run at a
// coarser rate (halved again whenever full) that keeps each period's lowest and highest |f|. The
// whole-run view draws from the full-rate buffer while it holds the whole run.
//
// The timeline: a cursor (a vertical line in every chart, the values at it above them) shows the
// scrubbed position; after a branch the abandoned future is kept as the previous branch (X, Y,
// fx, fy dashed) until cleared, so both outcomes stand side by side.
#pragma once

#include <QWidget>
#include <array>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include "figure_legend.h"
#include "implab/reference_curve.h"
#include "implab/scenario.h"
#include "implab/sim_runner.h"
#include "overlay_trace.h"
#include "plot_buffers.h"

class QChart;
class QChartView;
class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineSeries;
class QValueAxis;

namespace implab::ui {

class TimeWindowBar;

class PlotPanel : public QWidget {
  Q_OBJECT
 public:
  struct Options {
    bool x = true, y = true, force = true;
    bool controls = true;  // the window controls (off for exported figures)
    QString title_suffix;  // e.g. " (with impedance filter)"
  };
  static constexpr double kRecentSeconds = 120.0;
  static constexpr size_t kMaxWholeRunPoints = 200000;

  explicit PlotPanel(QWidget* parent = nullptr) : PlotPanel(Options{}, parent) {}
  explicit PlotPanel(const Options& opts, QWidget* parent = nullptr);

  void setScenario(const Scenario& sc);  // for the predicted force
  void append(const std::vector<RunnerSample>& samples);
  void clear();
  // The scrubbed position (nullopt: none, the plots follow the latest data).
  void setCursor(const std::optional<Snapshot>& at);
  QString cursorText() const;  // the read-out at the cursor; empty without one
  // What the window bar says of the curves the legends do not name ("dashed: the previous
  // branch"); empty when nothing.
  QString legendNote() const;
  // A branch at time t: the points after it become the previous branch (replacing any).
  void branchAt(double t);
  void clearPreviousBranch();
  bool hasPreviousBranch() const { return !buffers_.previous.empty(); }
  size_t previousBranchPoints() const { return buffers_.previous.size(); }
  void refresh();  // every chart, from the buffers
  // One chart per call, in turn: the main window's frame refreshes the charts round-robin, so each
  // updates at a third of the frame rate and a frame stays cheap. Returns the chart's view.
  QChartView* refreshNext();
  void setPaused(bool paused);
  // The ghost's curve follows the ghost's check box: off hides what the ghost drew before, too.
  void setGhostShown(bool shown);
  void setWholeRun(bool whole);
  void setWindowSeconds(double s);
  // The time axis held at [t0, t1] whatever the data (a video: the curves grow across it);
  // t1 <= t0 follows the data again.
  void setTimeRange(double t0, double t1);
  double windowSeconds() const { return window_s_; }
  void setDark(bool dark);
  // The charts drawn into a painter over a rectangle, stacked (PNG or SVG export, a video's
  // frame), or one chart; each chart refreshed from the buffers and laid out first. An export has
  // no kept runs' strip or window bar: a legend on top names the kept runs and the previous branch
  // (sharedLegend), each name whole, in rows that wrap.
  void renderTo(QPainter* painter, const QRectF& target);
  void renderChartTo(int chart, QPainter* painter, const QRectF& target);
  // The scale renderTo (charts > 1: renderChartTo) draws the charts' fonts at in `target`, each
  // view scaled whole: what a figure drawn beside them (the XY path) takes, for one type size.
  double renderScale(const QRectF& target, int charts) const;
  // The width renderTo's stacked charts take of `target`, at that scale (at most its width).
  double renderedWidth(const QRectF& target) const;
  // The legend an exported figure draws above its charts: the previous branch, then each shown
  // kept run, in its colour.
  FigureLegend sharedLegend() const;
  // The size of a one-chart figure whose chart takes `chart`: taller by the shared legend's rows.
  QSize chartFigureSize(QSize chart) const;
  // Lays the charts out now, their aligned plot areas included (alignPlotAreas' queued step), as
  // the event loop would: for a drawing made outside it (a video frame, an export).
  void settleLayout();
  QList<QChartView*> views() const { return views_; }
  size_t bufferedPoints() const { return buffers_.recent.size() + buffers_.whole.size(); }

  // Kept runs, drawn under the live run: one series per run in each chart (X, Y, |f|) in the
  // run's colour, and a check box per run above the charts that shows or hides it. Replaces the
  // set shown before.
  void setKeptRuns(const std::vector<OverlayTrace>& runs);
  void setKeptVisible(int id, bool visible);
  // Kept run id's series in chart i (views() order), nullptr if none (tests, exports).
  QLineSeries* keptSeries(int id, int chart) const;

  // A reference curve (reference_curve.h) dashed over the plots: x and y on the position charts
  // (named "reference"), fx and fy on the force chart ("reference fx", "reference fy"), each
  // min/max-decimated over the shown window like the live series; nullptr removes it.
  void setReference(const ReferenceCurve* ref);
  QList<QLineSeries*> referenceSeries() const;

 signals:
  void windowChanged(double seconds, bool whole);    // the window or whole-run setting changed
  void keptVisibilityToggled(int id, bool visible);  // a kept run's check box, by the user

 private:
  struct Point {
    double t;
    float x, y, xd, yd, xr, yr, fx, fy, gfx, gfy;
    float fmag;    // |f| [N]: what the series-spring estimate and the metrics measure
    float f_pred;  // Kt·Ke/(Kt+Ke)·δref with the values in force when it was recorded [N]
    bool ghost;
  };
  QChartView* addChart(const QString& title, const QString& y_title,
                       std::initializer_list<QLineSeries*> series);
  void refreshCharts(int only);  // −1: all
  void refillZoomed(int chart);  // after the user zoomed, panned or reset chart
  void fill(const std::deque<Point>& pts, double t0, double t1, int only);
  void fillSpan(const std::deque<Point>& pts, double t0, double t1, int chart);  // all four
  void fillPrevious(double t0, double t1, int only);
  void placeCursor(int chart);
  struct Kept {
    OverlayTrace trace;
    QList<QLineSeries*> series;  // one per chart
    QCheckBox* box = nullptr;
  };
  void fillKept(double t0, double t1, int only);
  void raiseLiveSeries();  // the live run drawn over everything added after it
  void hideMarkers();      // the cursor's, the kept runs' and the previous branch's
  // An export's drawing, from every chart refreshed now.
  void drawForExport(const std::function<void()>& draw);
  struct FigureParts {
    FigureLegend names;     // sharedLegend(), built once for the drawing
    QRectF legend, charts;  // the shared legend's strip (height 0: none) and the charts below
    double scale;           // the charts' scale, the strip's too
  };
  FigureParts figureParts(const QRectF& target, int charts) const;
  double legendViewHeight(const FigureLegend& legend) const;
  double chartsScale(const QRectF& target, int charts) const;  // the charts alone in target
  void paintSharedLegend(QPainter* painter, const FigureParts& parts) const;
  void fillReference(double t0, double t1, int only);

  Options opts_;
  Scenario sc_;
  struct ForcePeak {  // the whole run keeps each period's lowest and highest |f|
    float operator()(const Point& p) const { return p.fmag; }
  };
  PlotBuffers<Point, ForcePeak> buffers_;
  std::optional<Snapshot> cursor_;
  QList<QLineSeries*> cursor_lines_;                                             // one per chart
  QLineSeries *px_ = nullptr, *py_ = nullptr, *pfx_ = nullptr, *pfy_ = nullptr;  // previous
  std::array<QLineSeries*, 4> previousSeries() const { return {px_, py_, pfx_, pfy_}; }
  double window_s_ = 10.0;
  double fixed_t0_ = 0.0, fixed_t1_ = 0.0;  // [s], the held time axis when t1 > t0
  bool whole_run_ = false, paused_ = false, dark_ = false;
  bool ghost_shown_ = true;
  QList<QChartView*> views_;
  QList<QChart*> charts_;
  QList<int> chart_kind_;  // 0 = X, 1 = Y, 2 = force, per chart
  int next_chart_ = 0;
  QLineSeries *x_, *xd_, *xr_, *y_, *yd_, *yr_, *fx_, *fy_, *fmag_, *fpred_, *gfx_;
  TimeWindowBar* window_bar_ = nullptr;  // null without controls
  std::vector<Kept> kept_;
  QWidget* kept_bar_ = nullptr;  // the kept runs' check boxes
  struct ReferenceTrack {
    QLineSeries* series;
    int kind;  // the chart_kind_ it is drawn in
    std::vector<double> t, v;
  };
  std::vector<ReferenceTrack> reference_;
};

}  // namespace implab::ui
