#include "energy_plot.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QVBoxLayout>
#include <QtCharts/QAreaSeries>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

#include "chart_style.h"
#include "implab/energy.h"
#include "time_window_bar.h"
#include "zoom_chart_view.h"

namespace implab::ui {

namespace {
const QColor kFlagColour("#c0392b");

struct CurveStyle {
  const char* name;
  QColor colour;
  Qt::PenStyle style;
  double width;
};
// Okabe–Ito based: distinguishable with the common colour-vision deficiencies.
const CurveStyle kStyles[EnergyPlot::kCurves] = {
    {"ΔE = T + V − E₀", QColor("#2c3e50"), Qt::SolidLine, 1.4},
    {"W_u = ∫uᵀθ̇ dt", QColor("#56b4e9"), Qt::SolidLine, 4.0},  // wide: ΔE runs along it
    {"W_f = ∫fᵀẊ dt", QColor("#d55e00"), Qt::SolidLine, 1.6},
    {"balance B", QColor("#009e73"), Qt::SolidLine, 1.6},
    {"½ Kt |e|²", QColor("#0072b2"), Qt::SolidLine, 2.0},
    {"½ Ke δ² (wall)", QColor("#e69f00"), Qt::SolidLine, 2.0},
    {"dissipated in Dt", QColor("#cc79a7"), Qt::SolidLine, 1.6},
    {"dissipated in Be", QColor("#56b4e9"), Qt::SolidLine, 1.6},
    {"fᵀẊ", QColor("#c0392b"), Qt::SolidLine, 1.6},
};

}  // namespace

EnergyPlot::EnergyPlot(QWidget* parent) : QWidget(parent) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(0, 0, 0, 0);
  root->setSpacing(2);
  window_bar_ = new TimeWindowBar(window_s_, kRecentSeconds, this);
  root->addWidget(window_bar_);
  flag_label_ = new QLabel(this);
  flag_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  flag_label_->setWordWrap(true);  // never widens the tab
  flag_label_->setContentsMargins(4, 0, 4, 0);
  root->addWidget(flag_label_);
  connect(window_bar_, &TimeWindowBar::windowEdited, this, &EnergyPlot::setWindowSeconds);
  connect(window_bar_, &TimeWindowBar::wholeRunToggled, this, &EnergyPlot::setWholeRun);

  for (int i = 0; i < kCurves; ++i) {
    series_[i] = makeSeries(QString::fromUtf8(kStyles[i].name), kStyles[i].colour, kStyles[i].style,
                            kStyles[i].width);
    previous_series_[i] = makeSeries(QString::fromUtf8(kStyles[i].name) + tr(", previous branch"),
                                     kStyles[i].colour, Qt::DashLine, 1.2);
    previous_series_[i]->setVisible(false);
  }
  using C = Curve;
  // W_u under ΔE: the two coincide but for W_f and the balance.
  addChart(tr("Arm: ΔE = W_u − W_f + B  (E₀ = T₀ + V₀)"), tr("energy [J]"),
           {int(C::kWorkU), int(C::kArm), int(C::kWorkContact), int(C::kBalance)});
  addChart(
      tr("Stored in the target spring and the wall, dissipated in Dt and Be"), tr("energy [J]"),
      {int(C::kTargetSpring), int(C::kWallSpring), int(C::kDissipatedDt), int(C::kDissipatedBe)});
  addChart(tr("Power at the contact (arm on its surroundings)"), tr("power [W]"),
           {int(C::kContactPower)});
  root->addWidget(views_[0], 4);
  root->addWidget(views_[1], 4);
  root->addWidget(views_[2], 3);
  alignPlotAreas(charts_);  // one time axis under the other
  updateFlag();
  setDark(false);
}

void EnergyPlot::addChart(const QString& title, const QString& y_title, const QList<int>& curves) {
  QChart* c = makeChart(title);
  QValueAxis* ax = makeAxis(tr("t [s]"));
  QValueAxis* ay = makeAxis(y_title);
  c->addAxis(ax, Qt::AlignBottom);
  c->addAxis(ay, Qt::AlignLeft);
  auto attach = [&](QAbstractSeries* s) {
    c->addSeries(s);
    s->attachAxis(ax);
    s->attachAxis(ay);
  };
  // The band under the curves, the curves, then the lines on top.
  auto* upper = new QLineSeries(c);
  auto* lower = new QLineSeries(c);
  auto* band = new QAreaSeries(upper, lower);
  band->setName(tr("non-passive"));
  QColor fill = kFlagColour;
  fill.setAlpha(45);
  band->setBrush(fill);
  band->setPen(Qt::NoPen);
  attach(band);
  flag_bands_.append(band);
  for (int i : curves) attach(previous_series_[i]);  // under the live curves
  for (int i : curves) attach(series_[i]);
  QLineSeries* flag = makeSeries(tr("non-passive"), kFlagColour, Qt::DashLine, 2.0);
  attach(flag);
  flag_lines_.append(flag);
  QLineSeries* cursor = makeSeries(QStringLiteral("cursor"), QColor("#f5b041"), Qt::SolidLine, 1.5);
  attach(cursor);
  cursor_lines_.append(cursor);
  for (QLegendMarker* m : c->legend()->markers())
    if (m->series() == cursor || m->series() == band) m->setVisible(false);
  c->legend()->setFont(QFont(c->legend()->font().family(), 8));
  auto* v = new ZoomChartView(c, this);
  const int index = int(charts_.size());
  v->setOnViewChanged([this, index] { refillZoomed(index); });
  v->setMinimumHeight(120);
  charts_.append(c);
  views_.append(v);
  chart_curves_.append(curves);
  hidePreviousMarkers();
}

// The previous branch's curves have no legend entries (nine more names would not fit): the window
// bar names them.
void EnergyPlot::hidePreviousMarkers() {
  for (QChart* c : charts_)
    for (QLineSeries* p : previous_series_)
      for (QLegendMarker* m : c->legend()->markers(p)) m->setVisible(false);
}

double EnergyPlot::value(Curve c, const Snapshot& s) const {
  const EnergyFigures& e = s.energy;
  switch (c) {
    case Curve::kArm: return s.kinetic + s.potential - initial_energy_;
    case Curve::kWorkU: return e.work_u;
    case Curve::kWorkContact: return e.work_contact;
    case Curve::kBalance: return e.balance;
    case Curve::kTargetSpring: return e.target_spring;
    case Curve::kWallSpring: return e.wall_spring;
    case Curve::kDissipatedDt: return e.dissipated_dt;
    case Curve::kDissipatedBe: return e.dissipated_be;
    case Curve::kContactPower: return e.contact_power;
  }
  return 0.0;
}

void EnergyPlot::append(const std::vector<RunnerSample>& samples) {
  for (const RunnerSample& r : samples) {
    const Snapshot& s = r.main;
    if (!buffers_.recent.empty() && s.t < buffers_.recent.back().t) clear();  // a reset
    if (!have_initial_) {
      // T₀ + V₀ from the balance's definition, B = T + V − (T₀ + V₀) − W_u + W_f: exact at t = 0
      // and right whichever sample the plot starts from.
      const EnergyFigures& e = s.energy;
      initial_energy_ = s.kinetic + s.potential - e.work_u + e.work_contact - e.balance;
      have_initial_ = true;
    }
    Point p{s.t, {}, s.energy.nonpassive};
    for (int i = 0; i < kCurves; ++i) p.v[i] = float(value(Curve(i), s));
    buffers_.push(p);
    if (s.energy.nonpassive_t >= 0.0)
      flag_t_ = s.energy.nonpassive_t;
    else
      flag_t_.reset();
  }
  buffers_.bound(kRecentSeconds, kMaxWholeRunPoints);
  if (!samples.empty()) updateFlag();
}

void EnergyPlot::clear() {
  clearPreviousBranch();
  buffers_.clearRun();
  have_initial_ = false;
  flag_t_.reset();
  updateFlag();
}

void EnergyPlot::branchAt(double t) {
  if (buffers_.branchAt(t)) {  // else nothing came after the branch point: keep the previous one
    for (QLineSeries* p : previous_series_) {
      p->clear();  // until the next refresh draws this branch (none while zoomed)
      p->setVisible(true);
    }
    // Named beside the window's controls, not in the one-row legends, where it cut the
    // curves' names short ("dissipated i…" twice).
    window_bar_->setNote(tr("dashed: the previous branch"));
    hidePreviousMarkers();  // a series shown shows its marker again
  }
  // The flag belongs to the future just abandoned if it came after t.
  if (flag_t_ && *flag_t_ > t) flag_t_.reset();
  updateFlag();
}

void EnergyPlot::clearPreviousBranch() {
  buffers_.previous.clear();
  for (QLineSeries* p : previous_series_) {
    p->clear();
    p->setVisible(false);
  }
  window_bar_->setNote({});
}

QString EnergyPlot::cursorText() const { return window_bar_->cursorText(); }
QString EnergyPlot::legendNote() const { return window_bar_->note(); }

void EnergyPlot::setCursor(const std::optional<Snapshot>& at) {
  cursor_ = at;
  if (!at) return window_bar_->showCursor({});
  const EnergyFigures& e = at->energy;
  window_bar_->showCursor(
      tr("at t = %1 s:  ΔE = %2 J,  W_u = %3 J,  B = %4 J,  ½Kt|e|² = %5 J,  ½Keδ² = %6 J,  "
         "fᵀẊ = %7 W")
          .arg(at->t, 0, 'f', 4)
          .arg(value(Curve::kArm, *at), 0, 'g', 5)
          .arg(e.work_u, 0, 'g', 5)
          .arg(e.balance, 0, 'g', 3)
          .arg(e.target_spring, 0, 'g', 4)
          .arg(e.wall_spring, 0, 'g', 4)
          .arg(e.contact_power, 0, 'g', 4));
}

QString EnergyPlot::flagText() const {
  if (!flag_t_) return tr("Passivity: ok");
  return tr("Passivity: non-passive at t = %1 s").arg(*flag_t_, 0, 'f', 4);
}

void EnergyPlot::updateFlag() {
  if (flag_t_) {
    flag_label_->setText(tr("<b>%1</b> — more energy out than the loop held (%2 s window)")
                             .arg(flagText().toHtmlEscaped())
                             .arg(kPassivityWindow));
    flag_label_->setStyleSheet(QStringLiteral("color: %1;").arg(kFlagColour.name()));
    for (QLineSeries* l : flag_lines_)
      l->setName(tr("non-passive at t = %1 s").arg(*flag_t_, 0, 'f', 4));
  } else {
    flag_label_->setText(flagText());
    flag_label_->setStyleSheet(dark_ ? "color: #82e0aa;" : "color: #1e8449;");
  }
  for (int c = 0; c < charts_.size(); ++c) {
    // The flag's legend entry only while there is one, and once (in the first chart).
    for (QLegendMarker* m : charts_[c]->legend()->markers(flag_lines_[c]))
      m->setVisible(flag_t_.has_value() && c == 0);
  }
}

void EnergyPlot::setPaused(bool paused) {
  paused_ = paused;
  if (window_bar_) window_bar_->setPaused(paused);
  for (QChartView* v : views_) static_cast<ZoomChartView*>(v)->setInteractive(paused);
  if (!paused) window_bar_->showZoomResolution(-1, 0.0);  // running: no zoom
}

void EnergyPlot::setWholeRun(bool whole) {
  if (whole == whole_run_) return;
  whole_run_ = whole;
  window_bar_->showWholeRun(whole);
  refresh();
  emit windowChanged(window_s_, whole_run_);
}

void EnergyPlot::setWindowSeconds(double s) {
  const double w = std::clamp(s, 1.0, kRecentSeconds);
  if (w == window_s_) return;
  window_s_ = w;
  window_bar_->showWindow(window_s_);
  refresh();
  emit windowChanged(window_s_, whole_run_);
}

void EnergyPlot::setDark(bool dark) {
  dark_ = dark;
  for (QChart* c : charts_) applyChartTheme(c, dark);
  updateFlag();
}

QChartView* EnergyPlot::refreshNext() {
  const int c = next_chart_++ % int(charts_.size());
  refreshCharts(c);
  return views_[c];
}

void EnergyPlot::refresh() { refreshCharts(-1); }

void EnergyPlot::refreshCharts(int only) {
  if (only < 0) {
    for (int c = 0; c < charts_.size(); ++c) refreshCharts(c);
    return;
  }
  // While paused the user may have zoomed a chart: it is drawn over the user's axes.
  if (paused_ && charts_[only]->isZoomed()) return refillZoomed(only);
  window_bar_->showZoomResolution(only, 0.0);  // not zoomed
  const std::deque<Point>& pts = whole_run_ ? buffers_.wholeRun() : buffers_.recent;
  if (pts.empty()) {
    for (QLineSeries* s : series_) s->clear();
    for (QLineSeries* s : previous_series_) s->clear();
    return;
  }
  const auto [t0, t1] = shownSpan(pts, whole_run_, window_s_,
                                  cursor_ ? std::optional<double>(cursor_->t) : std::nullopt);
  fill(pts, t0, t1, only);
}

// A zoom (or pan) while paused: the curves drawn again over the zoomed time from the data held,
// as the plot panel does (PlotPanel::refillZoomed).
void EnergyPlot::refillZoomed(int c) {
  if (c < 0 || c >= charts_.size()) return;
  if (!charts_[c]->isZoomed()) return refreshCharts(c);  // a reset: the view follows the data
  QValueAxis* ax = axisOf(charts_[c], Qt::Horizontal);
  const double t0 = ax->min(), t1 = ax->max();
  const std::deque<Point>& pts = buffers_.sourceFor(t0);
  if (!pts.empty()) fill(pts, t0, t1, c, /*keep_axes=*/true);
  window_bar_->showZoomResolution(c, buffers_.coarseFor(t0, t1, kPlotBuckets));
}

// From the first point at or after t0, min/max per bucket (plot_buffers.h), so peaks (impacts,
// the flag's burst) survive.
void EnergyPlot::bucket(const std::deque<Point>& pts, double t0, double t1, const bool* wanted,
                        QList<QPointF>* out, double* lo, double* hi, std::vector<Span>* flagged) {
  const double width = (t1 - t0) / kPlotBuckets;
  const auto first = firstAtOrAfter(pts, t0);
  forEachBucket(first, pts.end(), t0, width, pointTime, [&](auto begin, auto end) {
    if (begin->t > t1) return false;
    for (int i = 0; i < kCurves; ++i)
      if (wanted[i])
        appendMinMax(
            begin, end, pointTime, [i](const Point& p) { return p.v[i]; }, &out[i], &lo[i], &hi[i]);
    for (auto p = begin; flagged && p != end; ++p) {
      if (!p->nonpassive) continue;
      if (!flagged->empty() && p->t - flagged->back().b <= 2 * width)
        flagged->back().b = p->t;
      else
        flagged->push_back({p->t, p->t});
    }
    return true;
  });
}

void EnergyPlot::fill(const std::deque<Point>& pts, double t0, double t1, int only,
                      bool keep_axes) {
  QList<QPointF> out[kCurves], previous[kCurves];
  double lo[kCurves], hi[kCurves];
  std::fill(std::begin(lo), std::end(lo), 1e300);
  std::fill(std::begin(hi), std::end(hi), -1e300);
  std::vector<Span> flagged;
  bool wanted[kCurves] = {};
  for (int c = 0; c < charts_.size(); ++c)
    if (only < 0 || only == c)
      for (int i : chart_curves_[c]) wanted[i] = true;
  bucket(pts, t0, t1, wanted, out, lo, hi, &flagged);
  // The previous branch over the same window; the axes span it too, so both outcomes show whole.
  if (!buffers_.previous.empty())
    bucket(buffers_.previous, t0, t1, wanted, previous, lo, hi, nullptr);
  for (int i = 0; i < kCurves; ++i) {
    if (!wanted[i]) continue;
    series_[i]->replace(out[i]);
    if (!buffers_.previous.empty()) previous_series_[i]->replace(previous[i]);
  }

  for (int c = 0; c < charts_.size(); ++c) {
    if (only >= 0 && only != c) continue;
    double ylo = 1e300, yhi = -1e300;
    for (int i : chart_curves_[c]) {
      ylo = std::min(ylo, lo[i]);
      yhi = std::max(yhi, hi[i]);
    }
    if (ylo > yhi) ylo = yhi = 0.0;
    const double min_span = c == 2 ? 1e-3 : 1e-4;  // [W], [J]: flat curves stay flat
    const double span = std::max(yhi - ylo, min_span), mid = 0.5 * (ylo + yhi);
    QValueAxis* ay = axisOf(charts_[c], Qt::Vertical);
    if (!keep_axes) {  // a zoomed chart keeps the user's axes, and its lines span them
      setNiceRange(axisOf(charts_[c], Qt::Horizontal), t0, t1);
      setNiceRange(ay, mid - 0.55 * span, mid + 0.55 * span);
    }
    const double y0 = ay->min(), y1 = ay->max();
    // The flag: a vertical line at its time, and the band over the failing steps.
    if (flag_t_ && *flag_t_ >= t0 && *flag_t_ <= t1)
      flag_lines_[c]->replace(QList<QPointF>{{*flag_t_, y0}, {*flag_t_, y1}});
    else
      flag_lines_[c]->clear();
    QList<QPointF> upper, lower;
    for (const Span& s : flagged) {
      const double b = std::max(s.b, s.a + 0.002 * (t1 - t0));  // visible however short
      upper << QPointF(s.a, y0) << QPointF(s.a, y1) << QPointF(b, y1) << QPointF(b, y0);
    }
    if (!upper.isEmpty()) lower << QPointF(t0, y0) << QPointF(t1, y0);
    flag_bands_[c]->upperSeries()->replace(upper);
    flag_bands_[c]->lowerSeries()->replace(lower);
    if (cursor_)
      cursor_lines_[c]->replace(QList<QPointF>{{cursor_->t, y0}, {cursor_->t, y1}});
    else
      cursor_lines_[c]->clear();
  }
}

void EnergyPlot::renderTo(QPainter* painter, const QRectF& target) {
  const int n = views_.size();
  const double h = target.height() / std::max(1, n);
  for (int i = 0; i < n; ++i) {
    const QRectF r(target.x(), target.y() + i * h, target.width(), h);
    views_[i]->render(painter, r, views_[i]->viewport()->rect());
  }
}

}  // namespace implab::ui
