// Zooming a paused plot and zooming back out: the time axis keeps about five labelled ticks, and
// the zoom's reset never builds one tick item per fine interval over the restored range (which
// froze the window when a reset run's 1 ms range had set the interval before the reset).
#include "zoom_chart_view.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QLineSeries>
#include <QValueAxis>

#include "chart_style.h"

namespace implab::ui {
namespace {

struct Plot {
  QChart* chart = makeChart("X");
  QValueAxis* t = makeAxis("t [s]");
  QValueAxis* y = makeAxis("X [m]");
  ZoomChartView view{chart, nullptr};
  Plot() {
    auto* s = makeSeries("X", Qt::black);
    for (int i = 0; i <= 230; ++i) s->append(i, 0.1 + 0.001 * i);
    chart->addSeries(s);
    chart->addAxis(t, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    s->attachAxis(t);
    s->attachAxis(y);
    view.resize(600, 300);
    setNiceRange(t, 0.0, 230.0);
    setNiceRange(y, 0.1, 0.33);
    view.setInteractive(true);  // paused
    view.show();
    QApplication::processEvents();  // laid out: a zoom needs the plot area
  }
  // Ticks of the axis over its range, as Qt Charts builds them for a dynamic interval.
  static double ticks(const QValueAxis* a) { return (a->max() - a->min()) / a->tickInterval(); }
};

TEST(ZoomChartView, AZoomedAxisKeepsAboutFiveTicks) {
  Plot p;
  ASSERT_DOUBLE_EQ(p.t->tickInterval(), 50.0);
  const QRectF area = p.chart->plotArea();
  // Zoom into a sixtieth of the width (230 s → about 4 s): the interval follows the range.
  p.chart->zoomIn(
      QRectF(area.left() + area.width() * 0.4, area.top(), area.width() / 60.0, area.height()));
  p.view.setInteractive(true);  // what a rubber band's release or a wheel turn ends with
  QMouseEvent release(QEvent::MouseButtonRelease, area.center(), area.center(), Qt::LeftButton,
                      Qt::NoButton, Qt::NoModifier);
  QCoreApplication::sendEvent(p.view.viewport(), &release);
  EXPECT_LT(p.t->max() - p.t->min(), 5.0);
  EXPECT_GE(Plot::ticks(p.t), 2.0) << "interval " << p.t->tickInterval();
  EXPECT_LE(Plot::ticks(p.t), 10.0) << "interval " << p.t->tickInterval();
}

TEST(ZoomChartView, ResettingAZoomRestoresTheRangeWithItsOwnTicks) {
  Plot p;
  const QRectF area = p.chart->plotArea();
  p.chart->zoomIn(QRectF(area.left(), area.top(), area.width() / 2, area.height()));
  // A reset run refreshes the axis to its first millisecond while the chart is still zoomed.
  setNiceRange(p.t, 0.0, 0.001);
  ASSERT_LT(p.t->tickInterval(), 1e-3);
  p.view.setInteractive(false);  // Run: the zoom is reset to the range from before it
  EXPECT_DOUBLE_EQ(p.t->min(), 0.0);
  EXPECT_DOUBLE_EQ(p.t->max(), 230.0);
  EXPECT_DOUBLE_EQ(p.t->tickInterval(), 50.0);
}

// A Shift+drag pan of a chart that was never zoomed: the view is the user's from then on (the
// plots' refresh keeps a zoomed chart's axes and redraws its data under them), and a right-click
// puts back the range from before the pan.
TEST(ZoomChartView, APanMakesTheViewTheUsersAndAResetUndoesIt) {
  Plot p;
  ASSERT_FALSE(p.chart->isZoomed());
  const QRectF area = p.chart->plotArea();
  const double px_per_s = area.width() / 230.0;
  const QPointF from = area.center(), to = from - QPointF(46.0 * px_per_s, 0.0);  // 46 s later
  auto send = [&](QEvent::Type type, QPointF at, Qt::MouseButton button, Qt::MouseButtons held,
                  Qt::KeyboardModifiers mods) {
    QMouseEvent ev(type, at, p.view.viewport()->mapToGlobal(at), button, held, mods);
    QCoreApplication::sendEvent(p.view.viewport(), &ev);
  };
  send(QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton, Qt::ShiftModifier);
  send(QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton, Qt::ShiftModifier);
  send(QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton, Qt::ShiftModifier);
  EXPECT_TRUE(p.chart->isZoomed());
  EXPECT_NEAR(p.t->min(), 46.0, 1e-6);
  EXPECT_NEAR(p.t->max(), 276.0, 1e-6);
  EXPECT_NEAR(p.y->min(), 0.1, 1e-12);  // a horizontal drag moves time only
  send(QEvent::MouseButtonPress, from, Qt::RightButton, Qt::RightButton, Qt::NoModifier);
  send(QEvent::MouseButtonRelease, from, Qt::RightButton, Qt::NoButton, Qt::NoModifier);
  EXPECT_FALSE(p.chart->isZoomed());
  EXPECT_DOUBLE_EQ(p.t->min(), 0.0);
  EXPECT_DOUBLE_EQ(p.t->max(), 230.0);
}

}  // namespace
}  // namespace implab::ui
