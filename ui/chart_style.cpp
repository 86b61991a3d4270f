#include "chart_style.h"

#include <QGraphicsLayout>
#include <QHash>
#include <QMetaObject>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

namespace implab::ui {

namespace {
constexpr int kChartMargin = 4;  // the left and right margins of a chart on its own
}

QChart* makeChart(const QString& title) {
  auto* c = new QChart;
  c->setTitle(title);
  QFont f = c->titleFont();
  f.setBold(true);
  c->setTitleFont(f);
  c->legend()->setAlignment(Qt::AlignTop);  // on top: every chart keeps the same plot width
  // Each entry a short piece of its line, dashes included: a dashed curve (the previous branch,
  // the series-spring estimate) is told from the solid one of the same colour.
  c->legend()->setMarkerShape(QLegend::MarkerShapeFromSeries);
  c->setMargins(QMargins(kChartMargin, 2, kChartMargin, 2));
  c->layout()->setContentsMargins(0, 0, 0, 0);
  c->setBackgroundRoundness(0);
  c->setAnimationOptions(QChart::NoAnimation);  // animation would lag the data
  return c;
}

QValueAxis* makeAxis(const QString& title) {
  auto* a = new QValueAxis;
  a->setTitleText(title);
  a->setLabelFormat("%.4g");
  a->setTickCount(6);
  a->setMinorTickCount(1);
  return a;
}

QLineSeries* makeSeries(const QString& name, QColor colour, Qt::PenStyle style, double width) {
  auto* s = new QLineSeries;
  s->setName(name);
  QPen pen(colour, width, style);
  pen.setCosmetic(true);
  s->setPen(pen);
  return s;
}

void applyChartTheme(QChart* chart, bool dark) {
  const QColor bg = dark ? QColor("#1e2227") : QColor("#ffffff");
  const QColor fg = dark ? QColor("#d5d8dc") : QColor("#2d3436");
  const QColor grid = dark ? QColor("#353b43") : QColor("#e4e4e0");
  chart->setBackgroundBrush(bg);
  chart->setTitleBrush(fg);
  chart->legend()->setLabelColor(fg);
  for (QAbstractAxis* a : chart->axes()) {
    a->setLabelsColor(fg);
    a->setTitleBrush(fg);
    a->setGridLineColor(grid);
    a->setMinorGridLineColor(grid.lighter(dark ? 80 : 103));
    a->setLinePenColor(fg);
  }
}

double niceStep(double raw) {
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

namespace {
// The nice step over [lo, hi], with the label format and the anchor that go with it.
double applyNiceFormat(QValueAxis* axis, double lo, double hi) {
  const double step = niceStep((hi - lo) / 5.0);
  // Fixed decimals from the step: Qt accumulates dynamic ticks, so %g would print the zero tick
  // as -1.4e-17.
  const int decimals = std::max(0, int(-std::floor(std::log10(step) + 1e-9)));
  axis->setLabelFormat(QStringLiteral("%.%1f").arg(decimals));
  axis->setTickType(QValueAxis::TicksDynamic);
  // Qt adds the interval tick after tick, so the zero tick lands at ±1e-17 and prints as "-0.00"
  // half the time; anchored a billionth of a step above zero it is always positive, and no label
  // or grid line moves visibly.
  axis->setTickAnchor(step * 1e-9);
  return step;
}
}  // namespace

void setNiceTicks(QValueAxis* axis) {
  const double lo = axis->min(), hi = axis->max();
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return;
  axis->setTickInterval(applyNiceFormat(axis, lo, hi));
}

QList<QValueAxis*> dynamicValueAxes(QChart* chart) {
  QList<QValueAxis*> dynamic;
  for (QAbstractAxis* a : chart->axes())
    if (auto* v = qobject_cast<QValueAxis*>(a); v && v->tickType() == QValueAxis::TicksDynamic)
      dynamic.push_back(v);
  return dynamic;
}

void resetZoom(QChart* chart) {
  const QList<QValueAxis*> dynamic = dynamicValueAxes(chart);
  for (QValueAxis* v : dynamic) v->setTickInterval(1e300);  // one tick, whatever the range
  chart->zoomReset();
  for (QValueAxis* v : dynamic) setNiceTicks(v);
}

void redrawKeepingView(QChart* chart, const std::function<void(double t0, double t1)>& draw) {
  QValueAxis* t = axisOf(chart, Qt::Horizontal);
  QValueAxis* v = axisOf(chart, Qt::Vertical);
  if (!t || !v) return;
  const double t0 = t->min(), t1 = t->max(), v0 = v->min(), v1 = v->max();
  draw(t0, t1);
  setNiceRange(t, t0, t1);
  setNiceRange(v, v0, v1);
}

void setNiceRange(QValueAxis* axis, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return;
  // The interval before the range: a wide range with the old, fine interval would make Qt Charts
  // build one item per tick (billions, when a force runs away before divergence is declared).
  const double step = applyNiceFormat(axis, lo, hi);
  if (step > axis->tickInterval()) {
    axis->setTickInterval(step);
    axis->setRange(lo, hi);
  } else {
    axis->setRange(lo, hi);
    axis->setTickInterval(step);
  }
}

void alignPlotAreas(const QList<QChart*>& charts) {
  struct Column {
    QList<QChart*> charts;
    // What each chart's labels and axis title take left of its plot area, its margin aside, as
    // its last layout found it (margins and plot area of one layout, so always consistent).
    QHash<QChart*, qreal> natural;
    bool pending = false;
  };
  auto column = std::make_shared<Column>();
  column->charts = charts;
  auto align = [column] {
    column->pending = false;
    qreal edge = 0;
    for (qreal n : std::as_const(column->natural)) edge = std::max(edge, n);
    for (QChart* c : column->charts) {
      if (!column->natural.contains(c)) continue;  // not laid out yet: it reports when it is
      QMargins m = c->margins();
      const int left = kChartMargin + int(std::lround(edge - column->natural[c]));
      if (m.left() == left) continue;  // aligned: no new layout, so no further call
      m.setLeft(left);
      c->setMargins(m);
    }
  };
  for (QChart* c : charts)
    QObject::connect(c, &QChart::plotAreaChanged, c, [column, c, align](const QRectF& area) {
      column->natural[c] = area.left() - c->margins().left();
      // Once the column's layouts are done, not from inside one (new margins lay it out again).
      if (!std::exchange(column->pending, true))
        QMetaObject::invokeMethod(c, align, Qt::QueuedConnection);
    });
}

QValueAxis* axisOf(QChart* chart, Qt::Orientation o) {
  return static_cast<QValueAxis*>(chart->axes(o).front());
}

void widenToShow(QValueAxis* axis, double lo, double hi) {
  if (lo >= axis->min() && hi <= axis->max()) return;
  const double a = std::min(lo, axis->min()), b = std::max(hi, axis->max());
  setNiceRange(axis, a - 0.05 * (b - a), b + 0.05 * (b - a));
}

}  // namespace implab::ui
