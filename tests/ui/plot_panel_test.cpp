// The force chart's series-spring line Kt·Ke/(Kt+Ke)·δref: each point keeps the gains and the wall
// in force when it was recorded, so a live change of Kt (or a branch with a new Kt) moves the line
// from then on and leaves the past's line as it was.
#include "plot_panel.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QImage>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPainter>
#include <QValueAxis>
#include <cmath>
#include <utility>

#include "chart_style.h"
#include "implab/scenario_io.h"

namespace implab::ui {
namespace {

RunnerSample heldInside(double t) {  // Pd 1 cm inside the paper's wall (X = 0.2 m, normal −X)
  RunnerSample r;
  r.main.t = t;
  r.main.step = long(std::lround(t * 1e4));
  r.k = r.main.step;
  r.main.pd = Eigen::Vector2d(0.21, 0.0);
  r.main.x = r.main.pd;
  return r;
}

// n + 1 rows of heldInside every dt seconds from t = 0, each edited by `edit`.
template <class Edit>
std::vector<RunnerSample> rowsOf(int n, double dt, Edit edit) {
  std::vector<RunnerSample> run;
  for (int i = 0; i <= n; ++i) {
    RunnerSample r = heldInside(i * dt);
    edit(r);
    run.push_back(r);
  }
  return run;
}

// The series of that name in any of the panel's charts; nullptr when none.
QLineSeries* seriesNamed(const PlotPanel& plots, const QString& name) {
  for (QChartView* v : plots.views())
    for (QAbstractSeries* s : v->chart()->series())
      if (s->name() == name) return static_cast<QLineSeries*>(s);
  return nullptr;
}

TEST(PlotPanel, ThePredictedForceKeepsThePastsGains) {
  PlotPanel plots;
  Scenario sc = builtinScenario("paper");  // Kt = 90 N/m, Ke = 2000 N/m
  plots.setScenario(sc);
  std::vector<RunnerSample> before, after;
  for (int i = 0; i <= 100; ++i) before.push_back(heldInside(i * 0.01));
  plots.append(before);
  sc.impedance.kt = Eigen::Vector2d(45.0, 45.0);  // the live change at t = 1 s
  plots.setScenario(sc);
  for (int i = 101; i <= 200; ++i) after.push_back(heldInside(i * 0.01));
  plots.append(after);
  plots.refresh();

  QLineSeries* line = seriesNamed(plots, QString::fromUtf8("Kt·Ke/(Kt+Ke)·δref"));
  ASSERT_NE(line, nullptr);
  const double old_f = 90.0 * 2000.0 / 2090.0 * 0.01, new_f = 45.0 * 2000.0 / 2045.0 * 0.01;
  int old_points = 0, new_points = 0;
  for (const QPointF& p : line->points()) {
    const bool past = p.x() <= 1.0 + 1e-9;
    EXPECT_NEAR(p.y(), past ? old_f : new_f, 1e-6) << "t = " << p.x();
    (past ? old_points : new_points)++;
  }
  EXPECT_GT(old_points, 10);
  EXPECT_GT(new_points, 10);
}

// "Whole run" draws every force peak: a 0.1 ms impact of 413 N between two rows of the 10 ms
// whole-run buffer, in a 30 s run (the full-rate buffer holds it all) and in a 200 s one (past the
// full-rate buffer's 120 s: the whole run's periods keep their highest |f|). The whole-run view
// drew one row every 10 ms and showed 310 N for a run that reached 413 N.
TEST(PlotPanel, TheWholeRunShowsEveryForcePeak) {
  for (const double length : {30.0, 200.0}) {
    PlotPanel plots;
    plots.setScenario(builtinScenario("paper"));
    const double spike_t = 14.8534;
    std::vector<RunnerSample> rows;
    const int n = int(std::lround(length * 1e4));
    for (int k = 0; k <= n; k += 10) {  // 1 kHz rows, and the impact's own step
      for (const int kk : {k, int(std::lround(spike_t * 1e4))}) {
        if (kk != k && !(kk > k && kk < k + 10)) continue;
        RunnerSample r = heldInside(kk * 1e-4);
        r.main.f = Eigen::Vector2d(kk == int(std::lround(spike_t * 1e4)) ? 413.0 : 17.0, 0.0);
        rows.push_back(r);
      }
      if (rows.size() >= 5000) {
        plots.append(rows);
        rows.clear();
      }
    }
    plots.append(rows);
    plots.setWholeRun(true);
    plots.refresh();
    QLineSeries* fx = seriesNamed(plots, "fx");
    ASSERT_NE(fx, nullptr);
    double peak = 0.0, peak_t = -1.0;
    for (const QPointF& p : fx->points())
      if (p.y() > peak) peak = p.y(), peak_t = p.x();
    EXPECT_DOUBLE_EQ(peak, 413.0) << length << " s run";
    EXPECT_NEAR(peak_t, spike_t, 1e-9) << length << " s run";
  }
}

// The ghost's curve follows its check box: turned off while paused, what the ghost drew before
// leaves the force chart (and so the exports, which draw these charts); turned on, it is back.
TEST(PlotPanel, TheGhostsCurveGoesWithTheGhost) {
  PlotPanel plots;
  plots.setScenario(builtinScenario("paper"));
  std::vector<RunnerSample> run;
  for (int i = 0; i <= 100; ++i) {
    RunnerSample r = heldInside(i * 0.01);
    r.has_ghost = true;
    r.ghost = r.main;
    r.ghost.f = Eigen::Vector2d(20.0, 0.0);
    run.push_back(r);
  }
  plots.append(run);
  plots.refresh();
  QLineSeries* ghost = seriesNamed(plots, QStringLiteral("ghost fx"));
  ASSERT_NE(ghost, nullptr);
  EXPECT_TRUE(ghost->isVisible());
  EXPECT_FALSE(ghost->points().isEmpty());
  plots.setGhostShown(false);
  EXPECT_FALSE(ghost->isVisible());
  EXPECT_TRUE(ghost->points().isEmpty());
  plots.setGhostShown(true);
  EXPECT_TRUE(ghost->isVisible());
  EXPECT_FALSE(ghost->points().isEmpty());
}

// The force chart draws |f| too, which the dashed series-spring estimate predicts: on a tilted
// wall fx and fy are its components, and neither of them reaches the estimate.
TEST(PlotPanel, TheForceChartDrawsTheMagnitudeTheEstimatePredicts) {
  PlotPanel plots;
  plots.setScenario(builtinScenario("paper"));
  std::vector<RunnerSample> run;
  for (int i = 0; i <= 100; ++i) {
    RunnerSample r = heldInside(i * 0.01);
    r.main.f = Eigen::Vector2d(3.0, -4.0);  // |f| = 5 N
    run.push_back(r);
  }
  plots.append(run);
  plots.refresh();
  QLineSeries* magnitude = seriesNamed(plots, QStringLiteral("|f|"));
  ASSERT_NE(magnitude, nullptr);
  ASSERT_FALSE(magnitude->points().isEmpty());
  for (const QPointF& p : magnitude->points()) EXPECT_NEAR(p.y(), 5.0, 1e-6) << "t = " << p.x();
}

// The three stacked charts share one time axis: their plot areas start and end at the same x,
// though their y labels differ in width ("0.22", "-0.150", "150").
TEST(PlotPanel, TheStackedChartsTimeAxesLineUp) {
  PlotPanel plots;
  plots.setScenario(builtinScenario("paper"));
  std::vector<RunnerSample> run;
  for (int i = 0; i <= 100; ++i) {
    RunnerSample r = heldInside(i * 0.01);
    r.main.x = Eigen::Vector2d(0.2 + 0.02 * r.main.t, -0.05 - 0.1 * r.main.t);
    r.main.f = Eigen::Vector2d(150.0 * r.main.t, 0.0);
    run.push_back(r);
  }
  plots.append(run);
  plots.resize(700, 800);
  plots.show();
  plots.refresh();
  for (int i = 0; i < 20; ++i) QApplication::processEvents();
  const QList<QChartView*> views = plots.views();
  ASSERT_EQ(views.size(), 3);
  const QRectF first = views[0]->chart()->plotArea();
  bool labels_differ = false;
  for (QChartView* v : views) {
    const QRectF area = v->chart()->plotArea();
    EXPECT_NEAR(area.left(), first.left(), 1.0) << v->chart()->title().toStdString();
    EXPECT_NEAR(area.right(), first.right(), 1.0) << v->chart()->title().toStdString();
    labels_differ |= v->chart()->margins().left() != views[0]->chart()->margins().left();
  }
  EXPECT_TRUE(labels_differ) << "the test's labels should need different margins";
}

// Zooming a paused whole-run plot draws the zoomed time again from the data held, not a magnified
// view of the 300 buckets drawn for the whole run (4 s of a 230 s run were five segments): from
// the full-rate buffer in its last 120 s, else from the whole run's (a point every 10 ms), and the
// window bar says when even that is coarser than the view. The frame's refresh leaves a zoomed
// chart alone, whichever chart it is.
TEST(PlotPanel, AZoomDrawsTheZoomedTimeFromTheDataHeld) {
  PlotPanel plots;
  plots.setScenario(builtinScenario("paper"));
  constexpr double kPi = 3.14159265358979323846;
  auto x_of = [&](double t) { return 0.2 + 0.01 * std::sin(2.0 * kPi * t); };  // 1 Hz
  std::vector<RunnerSample> run;
  for (long i = 0; i <= 230000; ++i) {  // 230 s, a row every 1 ms
    RunnerSample r = heldInside(i * 1e-3);
    r.main.x = Eigen::Vector2d(x_of(r.main.t), 0.0);
    r.main.f = Eigen::Vector2d(1.0 + std::sin(r.main.t), 0.0);
    run.push_back(r);
    if (run.size() == 10000) plots.append(std::exchange(run, {}));
  }
  plots.append(run);
  plots.resize(900, 900);
  plots.show();
  plots.setWholeRun(true);
  plots.setPaused(true);
  plots.refresh();
  for (int i = 0; i < 10; ++i) QApplication::processEvents();
  QLineSeries* x = seriesNamed(plots, "X");
  ASSERT_NE(x, nullptr);
  QChart* chart = plots.views()[0]->chart();
  auto* ax = static_cast<QValueAxis*>(chart->axes(Qt::Horizontal).front());
  ASSERT_NEAR(ax->max(), 230.0, 10.0);
  // A rubber band's zoom into [from, from + span] of the time axis, as a release ends it.
  auto zoom = [&](QChartView* v, double from, double span) {
    QChart* c = v->chart();
    auto* a = static_cast<QValueAxis*>(c->axes(Qt::Horizontal).front());
    const QRectF area = c->plotArea();
    const double px = area.width() / (a->max() - a->min());
    c->zoomIn(QRectF(area.left() + (from - a->min()) * px, area.top(), span * px, area.height()));
    QMouseEvent release(QEvent::MouseButtonRelease, area.center(), area.center(), Qt::LeftButton,
                        Qt::NoButton, Qt::NoModifier);
    QCoreApplication::sendEvent(v->viewport(), &release);
  };
  auto pointsIn = [](QLineSeries* s, double t0, double t1) {
    int n = 0;
    for (const QPointF& p : s->points()) n += p.x() >= t0 && p.x() <= t1;
    return n;
  };
  EXPECT_LT(pointsIn(x, 44.0, 48.0), 12);  // the whole run's 300 buckets: a few points in 4 s

  zoom(plots.views()[0], 44.0, 4.0);  // before the last 120 s: the whole run's 10 ms points
  const double t0 = ax->min(), t1 = ax->max();
  EXPECT_NEAR(t0, 44.0, 0.1);
  EXPECT_NEAR(t1, 48.0, 0.1);
  EXPECT_GE(pointsIn(x, t0, t1), 300);  // 400 rows of 10 ms, min/max per 13 ms bucket
  for (const QPointF& p : x->points())  // each point a row's own value, at its own time
    if (p.x() >= t0 && p.x() <= t1) {
      ASSERT_NEAR(p.y(), x_of(p.x()), 2e-6) << "t = " << p.x();
    }
  EXPECT_EQ(plots.legendNote(), "");  // 10 ms rows under 13 ms buckets: nothing hidden
  for (int i = 0; i < 3; ++i) plots.refreshNext();  // frames while paused
  EXPECT_DOUBLE_EQ(ax->min(), t0);                  // the user's zoom stays
  EXPECT_DOUBLE_EQ(ax->max(), t1);

  zoom(plots.views()[0], 46.0, 0.5);  // finer than the whole run's rows: said
  EXPECT_GE(pointsIn(x, ax->min(), ax->max()), 40);
  EXPECT_EQ(plots.legendNote(), "zoomed past the whole run's resolution: a point every 10 ms");

  // The force chart zoomed into the last 120 s, the X chart not: full rate there, and the frames
  // leave that zoom alone too (they checked the first chart only and reset it).
  QChartView* force = plots.views()[2];
  auto* fax = static_cast<QValueAxis*>(force->chart()->axes(Qt::Horizontal).front());
  resetZoom(chart);
  zoom(force, 200.0, 0.5);
  const double f0 = fax->min(), f1 = fax->max();
  QLineSeries* fx = seriesNamed(plots, "fx");
  EXPECT_GE(pointsIn(fx, f0, f1), 400);  // 500 rows of 1 ms
  for (const QPointF& p : fx->points())
    if (p.x() >= f0 && p.x() <= f1) {
      ASSERT_NEAR(p.y(), 1.0 + std::sin(p.x()), 2e-6) << "t = " << p.x();
    }
  for (int i = 0; i < 6; ++i) plots.refreshNext();
  EXPECT_DOUBLE_EQ(fax->min(), f0);
  EXPECT_DOUBLE_EQ(fax->max(), f1);
  EXPECT_EQ(plots.legendNote(), "");
  // Running again: every chart follows the data.
  plots.setPaused(false);
  plots.refresh();
  EXPECT_NEAR(fax->max(), 230.0, 10.0);
}

// A figure draws every chart from the data as it is when drawn: the window refreshes one chart a
// frame, and an export made between frames showed X at the latest time and the force a second
// earlier.
TEST(PlotPanel, AFigureDrawsEveryChartFromTheDataAsItIsNow) {
  PlotPanel plots;
  plots.setScenario(builtinScenario("paper"));
  plots.append(
      rowsOf(200, 0.01, [](RunnerSample& r) { r.main.f = Eigen::Vector2d(1.0 + r.main.t, 0.0); }));
  plots.resize(700, 800);
  plots.show();
  plots.refreshNext();  // one frame: the X chart only
  QLineSeries* fx = seriesNamed(plots, "fx");
  ASSERT_NE(fx, nullptr);
  EXPECT_TRUE(fx->points().isEmpty());
  QImage img(700, 800, QImage::Format_ARGB32);
  {
    QPainter p(&img);
    plots.renderTo(&p, QRectF(0, 0, 700, 800));
  }
  ASSERT_FALSE(fx->points().isEmpty());
  EXPECT_NEAR(fx->points().back().x(), 2.0, 1e-9);
  EXPECT_NEAR(fx->points().back().y(), 3.0, 1e-6);
}

}  // namespace
}  // namespace implab::ui
