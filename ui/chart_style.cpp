#include "chart_style.h"

#include <QGraphicsLayout>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

namespace implab::ui {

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
  c->setMargins(QMargins(4, 2, 4, 2));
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

void setNiceRange(QValueAxis* axis, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return;
  const double step = niceStep((hi - lo) / 5.0);
  // Fixed decimals from the step: Qt accumulates dynamic ticks, so %g would print the zero tick
  // as -1.4e-17.
  const int decimals = std::max(0, int(-std::floor(std::log10(step) + 1e-9)));
  axis->setLabelFormat(QStringLiteral("%.%1f").arg(decimals));
  // The interval before the range: a wide range with the old, fine interval would make Qt Charts
  // build one item per tick (billions, when a force runs away before divergence is declared).
  axis->setTickType(QValueAxis::TicksDynamic);
  // Qt adds the interval tick after tick, so the zero tick lands at ±1e-17 and prints as "-0.00"
  // half the time; anchored a billionth of a step above zero it is always positive, and no label
  // or grid line moves visibly.
  axis->setTickAnchor(step * 1e-9);
  if (step > axis->tickInterval()) {
    axis->setTickInterval(step);
    axis->setRange(lo, hi);
  } else {
    axis->setRange(lo, hi);
    axis->setTickInterval(step);
  }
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
