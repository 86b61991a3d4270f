#include "plot_panel.h"

#include <QCheckBox>
#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QGraphicsLayout>
#include <QLabel>
#include <QPainter>
#include <QPixmap>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <QtCharts/QXYSeries>
#include <algorithm>
#include <cmath>

#include "chart_style.h"
#include "flow_layout.h"
#include "implab/stability.h"
#include "time_window_bar.h"
#include "zoom_chart_view.h"

namespace implab::ui {

PlotPanel::PlotPanel(const Options& opts, QWidget* parent) : QWidget(parent), opts_(opts) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(0, 0, 0, 0);
  root->setSpacing(2);
  if (opts_.controls) {
    window_bar_ = new TimeWindowBar(window_s_, kRecentSeconds, this);
    root->addWidget(window_bar_);
    connect(window_bar_, &TimeWindowBar::windowEdited, this, &PlotPanel::setWindowSeconds);
    connect(window_bar_, &TimeWindowBar::wholeRunToggled, this, &PlotPanel::setWholeRun);
  }
  using namespace colours;
  x_ = makeSeries("X", kActual, Qt::SolidLine, 2.0);
  // Desired lines solid and thin: dashed strokes of many points are slow in the raster engine.
  xd_ = makeSeries("Xd", kDesired, Qt::SolidLine, 1.4);
  xr_ = makeSeries("Xr", kModified);
  y_ = makeSeries("Y", kActual, Qt::SolidLine, 2.0);
  yd_ = makeSeries("Yd", kDesired, Qt::SolidLine, 1.4);
  yr_ = makeSeries("Yr", kModified);
  fx_ = makeSeries("fx", kForceX, Qt::SolidLine, 2.0);
  fy_ = makeSeries("fy", kForceY);
  // |f|, which the dashed estimate predicts: on a tilted wall fx and fy are its components, and
  // neither reaches the estimate. Under fx, which it equals on the paper's wall.
  fmag_ = makeSeries("|f|", QColor("#7f8c8d"), Qt::SolidLine, 1.2);
  fpred_ = makeSeries("predicted", kPredicted, Qt::DashLine);
  fpred_->setName(QString::fromUtf8("Kt·Ke/(Kt+Ke)·δref"));
  gfx_ = makeSeries("ghost fx", kGhost, Qt::DashLine, 1.6);
  // The previous branch: named by the window's bar, and by a figure's shared legend.
  px_ = makeSeries(tr("previous branch"), kActual, Qt::DashLine, 1.4);
  py_ = makeSeries(tr("previous branch"), kActual, Qt::DashLine, 1.4);
  pfx_ = makeSeries(tr("previous branch"), kForceX, Qt::DashLine, 1.4);
  pfy_ = makeSeries(tr("fy, previous branch"), kForceY, Qt::DashLine, 1.4);
  auto cursorLine = [] {
    QLineSeries* c = makeSeries(QStringLiteral("cursor"), QColor("#f5b041"), Qt::SolidLine, 1.5);
    return c;
  };
  const QString s = opts_.title_suffix;
  if (opts_.x) {
    cursor_lines_.append(cursorLine());
    addChart(tr("End-effector X") + s, tr("X [m]"), {x_, xd_, xr_, px_, cursor_lines_.back()});
    chart_kind_.append(0);
  }
  if (opts_.y) {
    cursor_lines_.append(cursorLine());
    addChart(tr("End-effector Y") + s, tr("Y [m]"), {y_, yd_, yr_, py_, cursor_lines_.back()});
    chart_kind_.append(1);
  }
  if (opts_.force) {
    cursor_lines_.append(cursorLine());
    // The sensed force: the wall's, and the Ctrl+drag spring's while it pulls.
    addChart(tr("End-effector force (on its surroundings)") + s, tr("f [N]"),
             {fmag_, fx_, fy_, fpred_, gfx_, pfx_, pfy_, cursor_lines_.back()});
    chart_kind_.append(2);
  }
  for (QChart* c : charts_)
    for (QLegendMarker* m : c->legend()->markers())
      if (m->series()->name() == QStringLiteral("cursor")) m->setVisible(false);
  for (QLineSeries* p : previousSeries()) p->setVisible(false);
  for (QChartView* v : views_) root->addWidget(v, 1);
  alignPlotAreas(charts_);  // one time axis under the other
  setDark(false);
}

QChartView* PlotPanel::addChart(const QString& title, const QString& y_title,
                                std::initializer_list<QLineSeries*> series) {
  QChart* c = makeChart(title);
  QValueAxis* ax = makeAxis(tr("t [s]"));
  QValueAxis* ay = makeAxis(y_title);
  c->addAxis(ax, Qt::AlignBottom);
  c->addAxis(ay, Qt::AlignLeft);
  for (QLineSeries* s : series) {
    c->addSeries(s);
    s->attachAxis(ax);
    s->attachAxis(ay);
  }
  auto* v = new ZoomChartView(c, this);
  const int index = int(charts_.size());
  v->setOnViewChanged([this, index] { refillZoomed(index); });
  charts_.append(c);
  views_.append(v);
  return v;
}

void PlotPanel::setScenario(const Scenario& sc) { sc_ = sc; }

void PlotPanel::append(const std::vector<RunnerSample>& samples) {
  // The series-spring estimate with the Kt, Ke and wall of this moment: a later change moves the
  // line from there on, and the past keeps the line it had.
  const Eigen::Vector2d n = wallNormal(sc_.wall.normal_deg);
  const double k_series = seriesStiffness(sc_);
  for (const RunnerSample& r : samples) {
    const Snapshot& s = r.main;
    if (!buffers_.recent.empty() && s.t < buffers_.recent.back().t) clear();  // a reset
    const double delta_ref = -n.dot(s.pd - Eigen::Vector2d(sc_.wall.x, sc_.wall.y));
    Point p{s.t,
            float(s.x(0)),
            float(s.x(1)),
            float(s.pd(0)),
            float(s.pd(1)),
            float(s.pr(0)),
            float(s.pr(1)),
            float(s.f(0)),
            float(s.f(1)),
            float(r.has_ghost ? r.ghost.f(0) : 0.0),
            float(r.has_ghost ? r.ghost.f(1) : 0.0),
            float(s.f.norm()),
            float(k_series * std::max(0.0, delta_ref)),
            r.has_ghost};
    buffers_.push(p);
  }
  buffers_.bound(kRecentSeconds, kMaxWholeRunPoints);
}

void PlotPanel::clear() {
  buffers_.clearRun();
  clearPreviousBranch();
}

void PlotPanel::setCursor(const std::optional<Snapshot>& at) {
  cursor_ = at;
  if (!window_bar_) return;
  if (!at) return window_bar_->showCursor({});
  window_bar_->showCursor(tr("at t = %1 s:  X = %2 m, Y = %3 m, fx = %4 N, fy = %5 N, "
                             "|f| = %8 N, e = (%6, %7) mm")
                              .arg(at->t, 0, 'f', 4)
                              .arg(at->x(0), 0, 'f', 5)
                              .arg(at->x(1), 0, 'f', 5)
                              .arg(at->f(0), 0, 'f', 3)
                              .arg(at->f(1), 0, 'f', 3)
                              .arg(1e3 * at->e(0), 0, 'f', 3)
                              .arg(1e3 * at->e(1), 0, 'f', 3)
                              .arg(at->f.norm(), 0, 'f', 3));
}

QString PlotPanel::cursorText() const {
  return window_bar_ ? window_bar_->cursorText() : QString();
}
QString PlotPanel::legendNote() const { return window_bar_ ? window_bar_->note() : QString(); }

void PlotPanel::branchAt(double t) {
  if (!buffers_.branchAt(t)) return;  // nothing after the branch point: keep the previous one
  for (QLineSeries* p : previousSeries()) {
    p->clear();  // until the next refresh draws this branch (none while zoomed)
    p->setVisible(true);
  }
  // Named beside the window's controls: in the one-row legends its two entries cut the others'.
  if (window_bar_) window_bar_->setNote(tr("dashed: the previous branch"));
  hideMarkers();  // a series shown shows its marker again
}

void PlotPanel::clearPreviousBranch() {
  buffers_.previous.clear();
  for (QLineSeries* p : previousSeries()) {
    p->clear();
    p->setVisible(false);
  }
  if (window_bar_) window_bar_->setNote({});
}

void PlotPanel::setPaused(bool paused) {
  paused_ = paused;
  if (window_bar_) window_bar_->setPaused(paused);
  for (QChartView* v : views_) static_cast<ZoomChartView*>(v)->setInteractive(paused);
  if (!paused && window_bar_) window_bar_->showZoomResolution(-1, 0.0);  // running: no zoom
}

void PlotPanel::setWholeRun(bool whole) {
  whole_run_ = whole;
  if (window_bar_) window_bar_->showWholeRun(whole);
  refresh();
  emit windowChanged(window_s_, whole_run_);
}

void PlotPanel::setWindowSeconds(double s) {
  window_s_ = std::clamp(s, 1.0, kRecentSeconds);
  if (window_bar_) window_bar_->showWindow(window_s_);
  refresh();
  emit windowChanged(window_s_, whole_run_);
}

void PlotPanel::setTimeRange(double t0, double t1) {
  fixed_t0_ = t0;
  fixed_t1_ = t1;
}

void PlotPanel::setDark(bool dark) {
  dark_ = dark;
  for (QChart* c : charts_) applyChartTheme(c, dark);
}

void PlotPanel::refresh() { refreshCharts(-1); }

void PlotPanel::setGhostShown(bool shown) {
  if (shown == ghost_shown_) return;
  ghost_shown_ = shown;
  refresh();
}

QChartView* PlotPanel::refreshNext() {
  if (views_.isEmpty()) return nullptr;
  const int i = next_chart_++ % views_.size();
  refreshCharts(i);
  return views_[i];
}

void PlotPanel::refreshCharts(int only) {
  if (only < 0) {
    for (int c = 0; c < charts_.size(); ++c) refreshCharts(c);
    return;
  }
  // While paused the user may have zoomed a chart: it is drawn over the user's axes.
  if (paused_ && charts_[only]->isZoomed()) return refillZoomed(only);
  if (window_bar_) window_bar_->showZoomResolution(only, 0.0);  // not zoomed
  if (fixed_t1_ > fixed_t0_) {
    const std::deque<Point>& pts = buffers_.sourceFor(fixed_t0_);
    if (!pts.empty()) fill(pts, fixed_t0_, fixed_t1_, only);
    return;
  }
  const std::deque<Point>& pts = whole_run_ ? buffers_.wholeRun() : buffers_.recent;
  if (pts.empty()) return;
  const auto [t0, t1] = shownSpan(pts, whole_run_, window_s_,
                                  cursor_ ? std::optional<double>(cursor_->t) : std::nullopt);
  fillSpan(pts, t0, t1, only);
  placeCursor(only);
}

// Chart c's curves over [t0, t1]: the live run from pts, the previous branch, the kept runs and
// the reference.
void PlotPanel::fillSpan(const std::deque<Point>& pts, double t0, double t1, int c) {
  fill(pts, t0, t1, c);
  fillPrevious(t0, t1, c);
  fillKept(t0, t1, c);
  fillReference(t0, t1, c);
}

// A zoom (or pan) while paused: the curves drawn again over the zoomed time from the data held
// (PlotBuffers::sourceFor), the axes kept the user's. Before, a zoom only magnified the points
// drawn for the whole view: 4 s of a 230 s run were five segments. Where even the whole run's rows
// are coarser than the view, the window bar says so.
void PlotPanel::refillZoomed(int c) {
  if (c < 0 || c >= charts_.size()) return;
  if (!charts_[c]->isZoomed()) return refreshCharts(c);  // a reset: the view follows the data
  double period = 0.0;
  redrawKeepingView(charts_[c], [&](double t0, double t1) {
    const std::deque<Point>& pts = buffers_.sourceFor(t0);
    if (pts.empty()) return;
    fillSpan(pts, t0, t1, c);
    period = buffers_.coarseFor(t0, t1, kPlotBuckets);
  });
  placeCursor(c);  // across the user's Y range
  if (window_bar_) window_bar_->showZoomResolution(c, period);
}

// The previous branch over [t0, t1], min/max per bucket like the live series.
void PlotPanel::fillPrevious(double t0, double t1, int only) {
  const std::deque<Point>& previous = buffers_.previous;
  if (previous.empty()) return;
  const int kind_only = only < 0 ? -1 : chart_kind_[only];
  struct Track {
    QLineSeries* series;
    float Point::*field;
    int kind;
  };
  const Track tracks[] = {
      {px_, &Point::x, 0}, {py_, &Point::y, 1}, {pfx_, &Point::fx, 2}, {pfy_, &Point::fy, 2}};
  for (const Track& tr : tracks) {
    if (kind_only >= 0 && tr.kind != kind_only) continue;
    QList<QPointF> out;
    double lo = 1e300, hi = -1e300;
    const auto first = firstAtOrAfter(previous, t0);
    forEachBucket(
        first, previous.end(), t0, (t1 - t0) / kPlotBuckets, pointTime, [&](auto begin, auto end) {
          if (begin->t > t1) return false;
          appendMinMax(
              begin, end, pointTime, [&](const Point& p) { return p.*tr.field; }, &out, &lo, &hi);
          return true;
        });
    tr.series->replace(out);
    // The axis also spans the previous branch, so both outcomes show whole.
    if (out.isEmpty()) continue;
    for (int c = 0; c < charts_.size(); ++c)
      if (chart_kind_[c] == tr.kind) widenToShow(axisOf(charts_[c], Qt::Vertical), lo, hi);
  }
}

void PlotPanel::placeCursor(int c) {
  QLineSeries* line = c < cursor_lines_.size() ? cursor_lines_[c] : nullptr;
  if (!line) return;
  if (!cursor_) {
    line->clear();
    return;
  }
  const auto* ay = axisOf(charts_[c], Qt::Vertical);
  line->replace(QList<QPointF>{{cursor_->t, ay->min()}, {cursor_->t, ay->max()}});
}

void PlotPanel::fill(const std::deque<Point>& pts, double t0, double t1, int only) {
  const int kind_only = only < 0 ? -1 : chart_kind_[only];
  // From the first point at or after t0 to the last, min/max per bucket (plot_buffers.h).
  const auto first = firstAtOrAfter(pts, t0);
  const bool predict = sc_.wall.enabled && sc_.impedance.enabled;

  struct Track {
    QLineSeries* series;
    float Point::*field;
    int kind;  // the chart: 0 X, 1 Y, 2 force
    QList<QPointF> out;
    double ymin = 1e300, ymax = -1e300;
  };
  Track tracks[] = {{x_, &Point::x, 0, {}},     {xd_, &Point::xd, 0, {}},
                    {xr_, &Point::xr, 0, {}},   {y_, &Point::y, 1, {}},
                    {yd_, &Point::yd, 1, {}},   {yr_, &Point::yr, 1, {}},
                    {fx_, &Point::fx, 2, {}},   {fy_, &Point::fy, 2, {}},
                    {gfx_, &Point::gfx, 2, {}}, {fmag_, &Point::fmag, 2, {}}};
  QList<QPointF> pred;
  bool any_ghost = false;
  forEachBucket(first, pts.end(), t0, (t1 - t0) / kPlotBuckets, pointTime,
                [&](auto begin, auto end) {
                  for (Track& tr : tracks)
                    if (kind_only < 0 || tr.kind == kind_only)  // one chart: its tracks only
                      appendMinMax(
                          begin, end, pointTime, [&](const Point& p) { return p.*tr.field; },
                          &tr.out, &tr.ymin, &tr.ymax);
                  if (predict) pred.append({begin->t, begin->f_pred});
                  any_ghost = any_ghost || (ghost_shown_ && begin->ghost);
                  return !(begin->t > t1);  // up to the first bucket past t1, to the edge
                });
  for (Track& tr : tracks)
    if (kind_only < 0 || kind_only == tr.kind) tr.series->replace(tr.out);
  if (kind_only < 0 || kind_only == 2) {
    if (!any_ghost) gfx_->clear();
    gfx_->setVisible(any_ghost);
    fpred_->replace(pred);
    fpred_->setVisible(predict);
  }

  // Axes: time window; Y from what is shown, with a margin and a minimum span.
  auto range = [&](int kind, double min_span) {
    double lo = 1e300, hi = -1e300;
    for (const Track& tr : tracks) {
      if (tr.kind != kind || (tr.series == gfx_ && !any_ghost)) continue;
      lo = std::min(lo, tr.ymin);
      hi = std::max(hi, tr.ymax);
    }
    if (lo > hi) lo = hi = 0;
    const double span = std::max(hi - lo, min_span);
    const double mid = 0.5 * (lo + hi);
    return std::pair<double, double>(mid - 0.55 * span, mid + 0.55 * span);
  };
  for (int c = 0; c < charts_.size(); ++c) {
    const int kind = chart_kind_[c];
    if (kind_only >= 0 && kind != kind_only) continue;
    auto y = range(kind, kind == 2 ? 1.0 : 0.01);
    if (kind == 2)
      for (const QPointF& q : pred) y.second = std::max(y.second, q.y() * 1.05);
    setNiceRange(axisOf(charts_[c], Qt::Horizontal), t0, t1);
    setNiceRange(axisOf(charts_[c], Qt::Vertical), y.first, y.second);
  }
}

// ---------------------------------------------------------------------------------------------
// The reference curve

void PlotPanel::setReference(const ReferenceCurve* ref) {
  for (ReferenceTrack& r : reference_) {
    if (r.series->chart()) r.series->chart()->removeSeries(r.series);
    delete r.series;
  }
  reference_.clear();
  if (!ref) return;
  bool fx = false, fy = false;
  for (RefQuantity q : ref->quantities) {
    fx = fx || q == RefQuantity::kFx;
    fy = fy || q == RefQuantity::kFy;
  }
  for (size_t c = 0; c < ref->quantities.size(); ++c) {
    const RefQuantity q = ref->quantities[c];
    const int kind = q == RefQuantity::kX ? 0 : q == RefQuantity::kY ? 1 : 2;
    const int chart = int(chart_kind_.indexOf(kind));
    if (chart < 0) continue;  // this panel has no such chart
    QString name = tr("reference");
    if (kind == 2 && fx && fy) name += q == RefQuantity::kFx ? " fx" : " fy";
    const QColor colour = q == RefQuantity::kFy ? QColor("#b7950b") : QColor("#8e44ad");
    QLineSeries* s = makeSeries(name, colour, Qt::DashLine, 1.8);
    // Long dashes: a dashed stroke costs per dash, and these are on top of the live series.
    QPen pen = s->pen();
    pen.setDashPattern({5.0, 3.0});
    s->setPen(pen);
    QChart* ch = charts_[chart];
    ch->addSeries(s);
    s->attachAxis(ch->axes(Qt::Horizontal).front());
    s->attachAxis(ch->axes(Qt::Vertical).front());
    reference_.push_back({s, kind, ref->t, ref->values[c]});
  }
  setDark(dark_);  // the new legend entries in the theme's colours
  refresh();
}

QList<QLineSeries*> PlotPanel::referenceSeries() const {
  QList<QLineSeries*> out;
  for (const ReferenceTrack& r : reference_) out.append(r.series);
  return out;
}

// The reference over [t0, t1], min/max per bucket; the value axis widened to show it whole.
void PlotPanel::fillReference(double t0, double t1, int only) {
  const int kind_only = only < 0 ? -1 : chart_kind_[only];
  for (ReferenceTrack& r : reference_) {
    if (kind_only >= 0 && r.kind != kind_only) continue;
    QList<QPointF> out;
    double lo = 1e300, hi = -1e300;
    // The buckets walk the times; a time's value is the one at the same index.
    const auto time = [](const double& t) { return t; };
    const auto value = [&r](const double& t) { return r.v[size_t(&t - r.t.data())]; };
    // From the last point before t0 to the first bucket after t1, so the dashes reach the edges.
    auto first = std::lower_bound(r.t.begin(), r.t.end(), t0);
    if (first != r.t.begin()) --first;
    forEachBucket(first, r.t.end(), t0, (t1 - t0) / kPlotBuckets, time, [&](auto begin, auto end) {
      appendMinMax(begin, end, time, value, &out, &lo, &hi);
      return !(*begin > t1);
    });
    r.series->replace(out);
    if (out.isEmpty()) continue;
    for (int c = 0; c < charts_.size(); ++c)
      if (chart_kind_[c] == r.kind) widenToShow(axisOf(charts_[c], Qt::Vertical), lo, hi);
  }
}

// The curves every chart shares, named once above an exported figure's charts: the previous
// branch (dashed, in each chart in its curve's colour) and each shown kept run.
FigureLegend PlotPanel::sharedLegend() const {
  QList<LegendEntry> entries;
  const QLegend* legend = charts_.isEmpty() ? nullptr : charts_.front()->legend();
  const QColor text = legend ? legend->labelColor() : QColor(Qt::black);
  if (hasPreviousBranch() && px_->isVisible()) {
    QPen pen = px_->pen();
    pen.setColor(text);
    entries.append({tr("previous branch"), pen});
  }
  for (const Kept& k : kept_)
    if (!k.series.isEmpty() && k.series.front()->isVisible())
      entries.append({k.trace.name, k.series.front()->pen()});
  return FigureLegend(entries, legend ? legend->font() : font(), text);
}

double PlotPanel::chartsScale(const QRectF& target, int charts) const {
  if (views_.isEmpty()) return 1.0;
  const QRect view = views_.front()->viewport()->rect();
  if (view.width() <= 0 || view.height() <= 0) return 1.0;
  // QGraphicsView::render keeps the aspect ratio: the smaller of the two scales.
  return std::min(target.width() / view.width(),
                  target.height() / std::max(1, charts) / view.height());
}

// The shared legend's strip on top and the charts below it, both as wide as the charts are drawn:
// the legend is laid out over a chart view's width, so its height in view units (L) does not
// depend on the scale, and the scale s is the largest at which the strip (s·L) and the stacked
// charts (s·n·view height) fit the target's height and the charts its width.
PlotPanel::FigureParts PlotPanel::figureParts(const QRectF& target, int charts) const {
  FigureParts parts{sharedLegend(), QRectF(target.topLeft(), QSizeF(target.width(), 0.0)), target,
                    chartsScale(target, charts)};
  const double l = legendViewHeight(parts.names);
  if (l <= 0.0) return parts;
  const QRect view = views_.front()->viewport()->rect();
  const double s = std::min(target.width() / view.width(),
                            target.height() / (std::max(1, charts) * view.height() + l));
  parts.scale = s;
  parts.legend = QRectF(target.topLeft(), QSizeF(s * view.width(), s * l));
  parts.charts = QRectF(target.left(), target.top() + s * l, s * view.width(),
                        s * std::max(1, charts) * view.height());
  return parts;
}

// The legend's height laid out over a chart view's width, in view units; 0 without one.
double PlotPanel::legendViewHeight(const FigureLegend& legend) const {
  if (legend.isEmpty() || views_.isEmpty()) return 0.0;
  const QRect view = views_.front()->viewport()->rect();
  if (view.width() <= 0 || view.height() <= 0) return 0.0;
  return legend.height(view.width());
}

QSize PlotPanel::chartFigureSize(QSize chart) const {
  const double l = legendViewHeight(sharedLegend());
  if (l <= 0.0) return chart;
  const double scale = chartsScale(QRectF(QPointF(0, 0), QSizeF(chart)), 1);
  return chart + QSize(0, int(std::ceil(scale * l)));
}

void PlotPanel::paintSharedLegend(QPainter* painter, const FigureParts& parts) const {
  if (parts.legend.height() <= 0.0 || charts_.isEmpty()) return;
  painter->fillRect(parts.legend, charts_.front()->backgroundBrush());
  painter->save();
  painter->translate(parts.legend.topLeft());
  painter->scale(parts.scale, parts.scale);
  parts.names.paint(painter, QRectF(0.0, 0.0, parts.legend.width() / parts.scale,
                                    parts.legend.height() / parts.scale));
  painter->restore();
}

void PlotPanel::renderTo(QPainter* painter, const QRectF& target) {
  const int n = views_.size();
  drawForExport([&] {
    const FigureParts parts = figureParts(target, n);
    paintSharedLegend(painter, parts);
    const double h = parts.charts.height() / std::max(1, n);
    for (int i = 0; i < n; ++i) {
      const QRectF r(parts.charts.x(), parts.charts.y() + i * h, parts.charts.width(), h);
      views_[i]->render(painter, r, views_[i]->viewport()->rect());
    }
  });
}

double PlotPanel::renderScale(const QRectF& target, int charts) const {
  return figureParts(target, charts).scale;
}

void PlotPanel::renderChartTo(int chart, QPainter* painter, const QRectF& target) {
  if (chart < 0 || chart >= views_.size()) return;
  drawForExport([&] {
    const FigureParts parts = figureParts(target, 1);
    paintSharedLegend(painter, parts);
    views_[chart]->render(painter, parts.charts, views_[chart]->viewport()->rect());
  });
}

double PlotPanel::renderedWidth(const QRectF& target) const {
  if (views_.isEmpty()) return target.width();
  const double scale = renderScale(target, int(views_.size()));
  return std::min(target.width(), std::ceil(scale * views_.front()->viewport()->width()));
}

void PlotPanel::settleLayout() {
  for (int round = 0; round < 2; ++round) {  // the layout, the alignment, the layout it asks
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    for (QChart* c : charts_) QCoreApplication::sendPostedEvents(c, QEvent::MetaCall);
  }
  QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
}

void PlotPanel::drawForExport(const std::function<void()>& draw) {
  // Every chart from the buffers as they are now: in the window they refresh one per frame, and a
  // figure drawn between two frames would show its charts at different times.
  refresh();
  settleLayout();
  draw();
}

// ---------------------------------------------------------------------------------------------
// Kept runs

void PlotPanel::setKeptRuns(const std::vector<OverlayTrace>& runs) {
  for (Kept& k : kept_) {
    for (int c = 0; c < k.series.size(); ++c) {
      charts_[c]->removeSeries(k.series[c]);
      delete k.series[c];
    }
    delete k.box;
  }
  kept_.clear();
  if (!kept_bar_) {
    kept_bar_ = new QWidget(this);
    auto* l = new FlowLayout(kept_bar_);  // wraps: any number of runs within the window's width
    l->setContentsMargins(4, 0, 4, 0);
    l->addWidget(new QLabel(tr("Kept runs:"), kept_bar_));
    static_cast<QVBoxLayout*>(layout())->insertWidget(opts_.controls ? 1 : 0, kept_bar_);
  }
  QLayout* bar = kept_bar_->layout();
  for (const OverlayTrace& t : runs) {
    Kept k{t, {}, nullptr};
    for (int c = 0; c < charts_.size(); ++c) {
      const QString name = chart_kind_[c] == 2 ? t.name + QStringLiteral(" |f|") : t.name;
      QLineSeries* s = makeSeries(name, t.colour, Qt::SolidLine, 2.2);
      charts_[c]->addSeries(s);
      for (QAbstractAxis* a : charts_[c]->axes()) s->attachAxis(a);
      s->setVisible(t.visible);
      k.series.append(s);
    }
    if (opts_.controls) {
      k.box = new QCheckBox(t.name, kept_bar_);
      QPixmap swatch(14, 14);
      swatch.fill(t.colour);
      k.box->setIcon(QIcon(swatch));
      k.box->setChecked(t.visible);
      const int id = t.id;
      connect(k.box, &QCheckBox::toggled, this, [this, id](bool on) {
        setKeptVisible(id, on);
        emit keptVisibilityToggled(id, on);
      });
      bar->addWidget(k.box);
    }
    kept_.push_back(std::move(k));
  }
  kept_bar_->setVisible(!kept_.empty() && opts_.controls);
  raiseLiveSeries();
  refresh();
}

void PlotPanel::setKeptVisible(int id, bool visible) {
  for (Kept& k : kept_) {
    if (k.trace.id != id) continue;
    k.trace.visible = visible;
    for (QLineSeries* s : k.series) s->setVisible(visible);
    hideMarkers();
    if (k.box) {
      const QSignalBlocker block(k.box);
      k.box->setChecked(visible);
    }
  }
  refresh();
}

QLineSeries* PlotPanel::keptSeries(int id, int chart) const {
  for (const Kept& k : kept_)
    if (k.trace.id == id && chart >= 0 && chart < k.series.size()) return k.series[chart];
  return nullptr;
}

void PlotPanel::raiseLiveSeries() {
  // Qt Charts stacks series in the order they were added: add the live ones again, last.
  for (int c = 0; c < charts_.size(); ++c) {
    QList<QLineSeries*> live;
    switch (chart_kind_[c]) {
      case 0: live = {x_, xd_, xr_}; break;
      case 1: live = {y_, yd_, yr_}; break;
      default: live = {fmag_, fx_, fy_, fpred_, gfx_}; break;
    }
    if (c < cursor_lines_.size()) live.append(cursor_lines_[c]);
    for (QLineSeries* s : live) {
      const QList<QAbstractAxis*> axes = s->attachedAxes();
      charts_[c]->removeSeries(s);
      charts_[c]->addSeries(s);
      for (QAbstractAxis* a : axes) s->attachAxis(a);
    }
  }
  hideMarkers();
}

// In the window the kept runs' strip is their legend (with check boxes) and the window bar names
// the previous branch; an exported figure names them in its shared legend (sharedLegend). A chart's
// legend with a marker for each ran out of room and cut every name. Called again whenever a series
// is shown, which shows its marker again.
void PlotPanel::hideMarkers() {
  for (QChart* c : charts_) {
    for (QLegendMarker* m : c->legend()->markers()) {
      const bool kept = std::any_of(kept_.begin(), kept_.end(), [&](const Kept& k) {
        return k.series.contains(qobject_cast<QLineSeries*>(m->series()));
      });
      const bool previous =
          m->series() == px_ || m->series() == py_ || m->series() == pfx_ || m->series() == pfy_;
      if (m->series()->name() == QStringLiteral("cursor") || kept || previous) m->setVisible(false);
    }
  }
}

// Each visible kept run over [t0, t1], min/max per bucket like the live series; the Y axes grow
// to show them whole.
void PlotPanel::fillKept(double t0, double t1, int only) {
  for (const Kept& k : kept_) {
    if (!k.trace.visible || !k.trace.points) continue;
    const std::vector<OverlayPoint>& pts = *k.trace.points;
    const auto first = firstAtOrAfter(pts, t0), last = firstAfter(pts, t1);
    for (int c = 0; c < charts_.size() && c < k.series.size(); ++c) {
      if (only >= 0 && only != c) continue;
      const int kind = chart_kind_[c];
      auto value = [kind](const OverlayPoint& p) {
        return kind == 0 ? p.x : kind == 1 ? p.y : p.force;
      };
      QList<QPointF> out;
      double lo = 1e300, hi = -1e300;
      forEachBucket(first, last, t0, (t1 - t0) / kPlotBuckets, pointTime,
                    [&](auto begin, auto end) {
                      appendMinMax(begin, end, pointTime, value, &out, &lo, &hi);
                      return true;
                    });
      k.series[c]->replace(out);
      if (!out.isEmpty()) widenToShow(axisOf(charts_[c], Qt::Vertical), lo, hi);
    }
  }
}

}  // namespace implab::ui
