// The force chart's series-spring line Kt·Ke/(Kt+Ke)·δref: each point keeps the gains and the wall
// in force when it was recorded, so a live change of Kt (or a branch with a new Kt) moves the line
// from then on and leaves the past's line as it was.
#include "plot_panel.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QLineSeries>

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

}  // namespace
}  // namespace implab::ui
