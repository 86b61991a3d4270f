// The energy plot and the passivity flag, offscreen: every drawn point is a recorded row's energy
// figure (the decimation keeps the peaks), and a sudden stiffening (Kt 90 → 900 N/m while pressed
// on the wall, energy.h) raises the flag in the plot and the stability panel at the time a
// headless Simulator reports for the same change, while the paper run alone never does.
#include "energy_plot.h"

#include <gtest/gtest.h>

#include <QMouseEvent>
#include <QTemporaryDir>
#include <QtCharts/QAreaSeries>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <cmath>
#include <map>

#include "implab/simulator.h"
#include "labeled_slider.h"
#include "main_window.h"
#include "parameter_panel.h"
#include "plot_panel.h"
#include "stability_panel.h"
#include "timeline_bar.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

using test::settle;
using test::steps;
using Curve = EnergyPlot::Curve;

// The figure a curve must show for a row, read from the row's own fields (the plot keeps floats).
double exact(Curve c, const Snapshot& s, double e0);
double expected(Curve c, const Snapshot& s, double e0) { return float(exact(c, s, e0)); }
double exact(Curve c, const Snapshot& s, double e0) {
  const EnergyFigures& e = s.energy;
  switch (c) {
    case Curve::kArm: return s.kinetic + s.potential - e0;
    case Curve::kWorkU: return e.work_u;
    case Curve::kWorkContact: return e.work_contact;
    case Curve::kBalance: return e.balance;
    case Curve::kTargetSpring: return e.target_spring;
    case Curve::kWallSpring: return e.wall_spring;
    case Curve::kDissipatedDt: return e.dissipated_dt;
    case Curve::kDissipatedBe: return e.dissipated_be;
    case Curve::kContactPower: return e.contact_power;
  }
  return NAN;
}

TEST(EnergyPlot, SeriesAreTheRowsEnergyFiguresAndThePaperRunStaysPassive) {
  auto w = test::makeWindow(/*paused=*/true);
  w->showEnergyPlot();
  steps(*w, 85000);  // 8.5 s: the approach, the impact and the press on the wall
  EnergyPlot* plot = w->energyPlot();
  plot->refresh();
  const auto& rows = w->recorded();
  ASSERT_EQ(rows.front().t, 0.0);
  const double e0 = rows.front().kinetic + rows.front().potential;  // T₀ + V₀
  std::map<double, const Snapshot*> by_t;
  for (const Snapshot& s : rows) by_t[s.t] = &s;
  const double t_end = rows.back().t, t_begin = std::max(0.0, t_end - plot->windowSeconds());

  for (int i = 0; i < EnergyPlot::kCurves; ++i) {
    const Curve c = Curve(i);
    const QList<QPointF> pts = plot->series(c)->points();
    ASSERT_GT(pts.size(), 300) << "curve " << i;  // a window's worth, decimated
    double shown_max = -1e300, row_max = -1e300;
    for (const QPointF& p : pts) {
      const auto it = by_t.find(p.x());
      ASSERT_NE(it, by_t.end()) << "curve " << i << ": no row at t = " << p.x();
      // ΔE: the plot takes T₀ + V₀ from the balance's definition; the rest are the rows' figures.
      if (c == Curve::kArm) {
        EXPECT_NEAR(p.y(), exact(c, *it->second, e0), 1e-6) << "t = " << p.x();
      } else {
        EXPECT_EQ(p.y(), expected(c, *it->second, e0)) << "curve " << i << ", t = " << p.x();
      }
      shown_max = std::max(shown_max, p.y());
    }
    for (const Snapshot& s : rows)
      if (s.t >= t_begin - 1e-9) row_max = std::max(row_max, expected(c, s, e0));
    // The min/max decimation keeps the peak of the window (the impact's).
    if (c != Curve::kArm) {
      EXPECT_EQ(shown_max, row_max) << "curve " << i;
    }
    EXPECT_NEAR(pts.front().x(), t_begin, 0.01);
    EXPECT_EQ(pts.back().x(), t_end);
  }
  // The run pressed on the wall: there is something in the wall's spring and at the contact.
  EXPECT_GT(rows.back().energy.wall_spring, 0.0);
  // The paper run alone never raises the flag.
  for (const Snapshot& s : rows) ASSERT_FALSE(s.energy.nonpassive) << "t = " << s.t;
  EXPECT_FALSE(plot->flagTime());
  EXPECT_TRUE(plot->flagLine()->points().isEmpty());
  EXPECT_EQ(w->stability()->passivityText(), "Passivity: ok");
}

// A branch of the timeline keeps the abandoned future in the energy plot too, dashed, as the plot
// panel does: Kt 90 -> 45 at 6 s of a 7 s run. The previous branch's points are the first run's
// rows after 6 s, the live curve is the new branch's, and "clear" drops the previous branch.
TEST(EnergyPlot, ABranchKeepsThePreviousBranchUntilCleared) {
  auto w = test::makeWindow(/*paused=*/true);
  w->showEnergyPlot();
  steps(*w, 70000);
  std::map<double, Snapshot> first;  // the run before the branch
  for (const Snapshot& s : w->recorded()) first[s.t] = s;
  ASSERT_EQ(first.rbegin()->first, 7.0);
  const double e0 = first.at(0.0).kinetic + first.at(0.0).potential;
  emit w->timelineBar()->scrubbed(60000);
  settle(*w);
  w->parameters()->kt()->field()->setValue(45.0);  // typed into the field: a branch at 6 s
  settle(*w);
  EnergyPlot* plot = w->energyPlot();
  ASSERT_TRUE(plot->hasPreviousBranch());
  // The window bar names the previous branch; no legend entry does (in the one-row legends its
  // names crowded the live curves' out: "dissipated i…" twice), and so do both plots.
  EXPECT_EQ(plot->legendNote(), "dashed: the previous branch");
  EXPECT_EQ(w->plots()->legendNote(), "dashed: the previous branch");
  for (QChartView* v : plot->views())
    for (QLegendMarker* m : v->chart()->legend()->markers())
      EXPECT_FALSE(m->isVisible() && m->label().contains("previous")) << m->label().toStdString();
  for (QChartView* v : w->plots()->views())
    for (QLegendMarker* m : v->chart()->legend()->markers())
      EXPECT_FALSE(m->isVisible() && m->label().contains("previous")) << m->label().toStdString();
  {  // An exported figure has no window bar: the legend above its charts names the previous
     // branch, once for the three charts, and the charts' legends name the live curves.
    QTemporaryDir dir;
    w->exportRun({dir.path(), "b", 1600, false, true, false, false});
    const QByteArray svg = test::readAll(dir.filePath("b-plots.svg"));
    EXPECT_EQ(svg.count(">previous branch<"), 1);
    EXPECT_EQ(svg.count(">fy, previous branch<"), 0);
    EXPECT_TRUE(svg.contains(">fx<"));         // and the force legend names the rest
    for (QChartView* v : w->plots()->views())  // and the window's legends are as they were
      for (QLegendMarker* m : v->chart()->legend()->markers())
        EXPECT_FALSE(m->isVisible() && m->label().contains("previous")) << m->label().toStdString();
  }
  steps(*w, 10000);  // the new branch to 7 s
  plot->refresh();
  std::map<double, const Snapshot*> second;
  for (const Snapshot& s : w->recorded()) second[s.t] = &s;
  ASSERT_EQ(second.rbegin()->first, 7.0);

  for (const Curve c : {Curve::kTargetSpring, Curve::kWorkU, Curve::kContactPower}) {
    const QList<QPointF> prev = plot->previousSeries(c)->points();
    ASSERT_GE(prev.size(), 30) << int(c);  // 1 s of a 10 s window of 300 buckets
    EXPECT_TRUE(plot->previousSeries(c)->isVisible());
    bool differs = false;
    for (const QPointF& p : prev) {
      ASSERT_GT(p.x(), 6.0);  // only the abandoned future
      const auto it = first.find(p.x());
      ASSERT_NE(it, first.end()) << "t = " << p.x();
      EXPECT_EQ(p.y(), expected(c, it->second, e0)) << int(c) << ", t = " << p.x();
      differs |= p.y() != expected(c, *second.at(p.x()), e0);
    }
    EXPECT_TRUE(differs) << "Kt 45 and Kt 90 gave the same curve " << int(c);
    for (const QPointF& p : plot->series(c)->points()) {  // the live curve: the new branch
      const auto it = second.find(p.x());
      ASSERT_NE(it, second.end()) << "t = " << p.x();
      EXPECT_EQ(p.y(), expected(c, *it->second, e0)) << int(c) << ", t = " << p.x();
    }
  }
  emit w->timelineBar()->clearBranchRequested();
  EXPECT_FALSE(plot->hasPreviousBranch());
  EXPECT_TRUE(plot->legendNote().isEmpty());
  EXPECT_TRUE(w->plots()->legendNote().isEmpty());
  EXPECT_TRUE(plot->previousSeries(Curve::kTargetSpring)->points().isEmpty());
  EXPECT_FALSE(plot->previousSeries(Curve::kTargetSpring)->isVisible());
}

TEST(EnergyPlot, AStiffeningRaisesTheFlagWhereCoreSaysInThePlotAndTheStabilityPanel) {
  // Core's own account of the same change, headless: the paper to 8 s, Kt = 900 N/m, 0.3 s more.
  const Scenario paper = builtinScenario("paper");
  Scenario stiff = paper;
  stiff.impedance.kt = Eigen::Vector2d(900.0, 900.0);
  Simulator sim(paper);
  while (sim.snapshot().t < 8.0 - 1e-9) ASSERT_TRUE(sim.step());
  sim.setScenario(stiff);
  while (sim.snapshot().t < 8.3 - 1e-9) ASSERT_TRUE(sim.step());
  const double t_core = sim.snapshot().energy.nonpassive_t;
  ASSERT_GT(t_core, 8.0);
  ASSERT_LT(t_core, 8.0 + kPassivityWindow);

  auto w = test::makeWindow(/*paused=*/true);
  w->showEnergyPlot();
  steps(*w, 80000);
  EXPECT_EQ(w->stability()->passivityText(), "Passivity: ok");
  ASSERT_TRUE(w->apply(stiff));  // a live change, as the Kt slider makes it
  steps(*w, 3000);
  EnergyPlot* plot = w->energyPlot();
  plot->refresh();

  ASSERT_TRUE(plot->flagTime());
  EXPECT_EQ(*plot->flagTime(), t_core);
  EXPECT_EQ(w->recorded().back().energy.nonpassive_t, t_core);
  const QString at = QString::number(t_core, 'f', 4);
  EXPECT_EQ(w->stability()->passivityText(), "Passivity: non-passive at t = " + at + " s");
  EXPECT_EQ(plot->flagText(), "Passivity: non-passive at t = " + at + " s");
  // The marked line stands at that time in every chart, named with it.
  for (QChartView* v : plot->views()) {
    QLineSeries* line = nullptr;
    for (QAbstractSeries* s : v->chart()->series())
      if (s->name().startsWith("non-passive at")) line = static_cast<QLineSeries*>(s);
    ASSERT_NE(line, nullptr);
    ASSERT_EQ(line->points().size(), 2);
    EXPECT_EQ(line->points()[0].x(), t_core);
    EXPECT_EQ(line->points()[1].x(), t_core);
    EXPECT_EQ(line->name(), "non-passive at t = " + at + " s");
  }
  // The band covers the recorded steps where the condition fails, the first at t_core or later.
  double first_flagged = -1.0;
  for (const Snapshot& s : w->recorded())
    if (s.energy.nonpassive) {
      first_flagged = s.t;
      break;
    }
  ASSERT_GE(first_flagged, t_core);
  QAreaSeries* band = nullptr;
  for (QAbstractSeries* s : plot->views().front()->chart()->series())
    if (auto* a = qobject_cast<QAreaSeries*>(s)) band = a;
  ASSERT_NE(band, nullptr);
  ASSERT_FALSE(band->upperSeries()->points().isEmpty());
  EXPECT_EQ(band->upperSeries()->points().front().x(), first_flagged);

  // A reset starts a passive run again: the flag goes.
  w->runner().reset();
  steps(*w, 100);
  EXPECT_EQ(w->stability()->passivityText(), "Passivity: ok");
  EXPECT_FALSE(plot->flagTime());
}

// A zoom into a paused whole-run energy plot draws the zoomed second again from the rows held (the
// full-rate buffer there), not a magnified view of the 300 buckets drawn for the whole 20 s; the
// frames leave the zoom alone, and a reset follows the data again.
TEST(EnergyPlot, AZoomDrawsTheZoomedTimeFromTheRowsHeld) {
  auto w = test::makeWindow(/*paused=*/true);
  w->showEnergyPlot();
  steps(*w, 200000);  // 20 s
  EnergyPlot* plot = w->energyPlot();
  plot->setWholeRun(true);
  plot->refresh();
  settle(*w);
  QLineSeries* work = plot->series(Curve::kWorkU);
  QChartView* view = plot->views()[0];
  ASSERT_TRUE(view->chart()->series().contains(work));
  auto pointsIn = [&](double t0, double t1) {
    int n = 0;
    for (const QPointF& p : work->points()) n += p.x() >= t0 && p.x() <= t1;
    return n;
  };
  EXPECT_LT(pointsIn(10.0, 11.0), 40);  // 300 buckets over 20 s: 15 in a second, twice
  auto* ax = static_cast<QValueAxis*>(view->chart()->axes(Qt::Horizontal).front());
  const QRectF area = view->chart()->plotArea();
  const double px = area.width() / (ax->max() - ax->min());
  view->chart()->zoomIn(
      QRectF(area.left() + (10.0 - ax->min()) * px, area.top(), 1.0 * px, area.height()));
  QMouseEvent release(QEvent::MouseButtonRelease, area.center(), area.center(), Qt::LeftButton,
                      Qt::NoButton, Qt::NoModifier);
  QCoreApplication::sendEvent(view->viewport(), &release);
  const double t0 = ax->min(), t1 = ax->max();
  ASSERT_NEAR(t1 - t0, 1.0, 0.05);
  EXPECT_GE(pointsIn(t0, t1), 300);  // a row every 1 ms, min/max per 3.3 ms bucket
  EXPECT_EQ(plot->legendNote(), "");
  for (int i = 0; i < 6; ++i) plot->refreshNext();
  EXPECT_DOUBLE_EQ(ax->min(), t0);
  EXPECT_DOUBLE_EQ(ax->max(), t1);
  QMouseEvent right(QEvent::MouseButtonRelease, area.center(), area.center(), Qt::RightButton,
                    Qt::NoButton, Qt::NoModifier);
  QCoreApplication::sendEvent(view->viewport(), &right);  // reset: the whole run again
  EXPECT_NEAR(ax->max() - ax->min(), 20.0, 2.0);
}

}  // namespace
}  // namespace implab::ui
