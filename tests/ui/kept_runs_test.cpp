// Kept runs as a user keeps them, offscreen: the default name, metrics equal to core's headless
// runMetrics of the same experiment (a second path, exactly), the trace equal to the rows the
// window recorded, numeric sorting in the Runs table, the exported CSV, Save + Open restoring them,
// hiding a run hiding its series, and a malformed kept_runs refused.
#include "kept_runs.h"

#include <gtest/gtest.h>

#include <QCheckBox>
#include <QCoreApplication>
#include <QFile>
#include <QHeaderView>
#include <QImage>
#include <QPainter>
#include <QScrollBar>
#include <QSlider>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "app_settings.h"
#include "implab/atomic_file.h"
#include "implab/scenario_io.h"
#include "implab/sweep.h"
#include "labeled_slider.h"
#include "main_window.h"
#include "parameter_panel.h"
#include "plot_panel.h"
#include "runs_table.h"
#include "timeline_bar.h"
#include "window_fixture.h"
#include "xy_path_plot.h"

namespace implab::ui {
namespace {

using test::settle;
using test::waitUntil;

// The paper's ramp started 1 cm from the wall: contact at 0.5 s, a short run with an impact.
Scenario contactScenario(double kt) {
  Scenario sc = builtinScenario("paper");
  sc.trajectory.x0 = 0.19;
  sc.impedance.kt.setConstant(kt);
  sc.sim.duration = 1.2;
  return sc;
}

// The window runs sc from t = 0 for n steps (paused, stepping), then keeps the run.
void runAndKeep(MainWindow& w, const Scenario& sc, long n) {
  ASSERT_TRUE(w.loadScenario(sc));
  w.runner().stepBy(n);
  ASSERT_TRUE(waitUntil([&] {
    settle(w);
    return !w.recorded().empty() && w.recorded().back().step == n;
  }));
  const size_t before = w.keptRuns()->runs().size();
  w.keepRun();
  ASSERT_TRUE(waitUntil([&] { return w.keptRuns()->runs().size() == before + 1; }));
}

void expectSameMetrics(const RunMetrics& a, const RunMetrics& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.first_contact_s, b.first_contact_s);
  EXPECT_EQ(a.peak_force_n, b.peak_force_n);
  EXPECT_EQ(a.impact_peak_n, b.impact_peak_n);
  EXPECT_EQ(a.final_force_n, b.final_force_n);
  EXPECT_EQ(a.final_error_n, b.final_error_n);
  EXPECT_EQ(a.overshoot_n, b.overshoot_n);
  EXPECT_EQ(a.settling_time_s, b.settling_time_s);
  EXPECT_EQ(a.contact_losses, b.contact_losses);
  EXPECT_EQ(a.max_penetration_m, b.max_penetration_m);
}

std::vector<std::string> splitCsv(const std::string& line) {  // no quoted fields here
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// The strip of kept-run check boxes wraps: fourteen long names fit a 700 px panel, on as many
// rows as their widths need, none clipped or overlapping, and the panel's minimum width stays
// that of its widest box (a one-row strip made the window as wide as all the names together).
TEST(KeptRunsStrip, ManyRunsWrapWithinThePanelsWidth) {
  PlotPanel panel;
  std::vector<OverlayTrace> runs;
  for (int i = 0; i < 14; ++i) {
    OverlayTrace t;
    t.id = i + 1;
    t.name = QStringLiteral("Kt=%1 Dt=%2 Ke=%3").arg(10 * (i + 1)).arg(20 + i).arg(1000 * (i + 1));
    t.colour = QColor::fromHsv((i * 25) % 360, 200, 200);
    t.points = std::make_shared<const std::vector<OverlayPoint>>();
    runs.push_back(t);
  }
  panel.setKeptRuns(runs);
  panel.resize(700, 700);
  panel.show();
  QCoreApplication::processEvents();
  QList<QCheckBox*> boxes;
  for (QCheckBox* b : panel.findChildren<QCheckBox*>())
    if (b->text().startsWith(QStringLiteral("Kt="))) boxes.append(b);
  ASSERT_EQ(boxes.size(), 14);
  QWidget* bar = boxes.front()->parentWidget();
  EXPECT_LE(bar->width(), 700);
  int total = 0, widest = 0;
  std::set<int> rows;
  for (QCheckBox* b : boxes) {
    EXPECT_TRUE(b->isVisible());
    EXPECT_GE(b->geometry().left(), 0);
    EXPECT_LE(b->geometry().right(), bar->width() - 1) << b->text().toStdString();
    EXPECT_LE(b->geometry().bottom(), bar->height() - 1) << b->text().toStdString();
    total += b->width();
    widest = std::max(widest, b->width());
    rows.insert(b->y());
    for (QCheckBox* o : boxes) {
      if (o == b) continue;
      EXPECT_FALSE(b->geometry().intersects(o->geometry()));
    }
  }
  EXPECT_GE(int(rows.size()), (total + bar->width() - 1) / bar->width());  // at least this many
  EXPECT_LT(panel.minimumSizeHint().width(), total / 2);
  EXPECT_GE(panel.minimumSizeHint().width(), widest);
  // The strip is the kept runs' legend: the charts' legends name only the live curves (fourteen
  // more markers left no room for any name), in the window and in a figure's panel alike.
  PlotPanel::Options figure_opts;
  figure_opts.controls = false;
  PlotPanel figure(figure_opts);
  figure.setKeptRuns(runs);
  figure.resize(1200, 900);
  figure.show();  // a legend lays its markers out when shown
  QCoreApplication::processEvents();
  for (const OverlayTrace& t : runs) {
    for (PlotPanel* p : {&panel, &figure}) {
      QLineSeries* s = p->keptSeries(t.id, 0);
      ASSERT_NE(s, nullptr);
      for (QLegendMarker* m : s->chart()->legend()->markers(s)) EXPECT_FALSE(m->isVisible());
    }
  }
  // Hiding a run and showing it again (its check box) keeps its marker out of the legend: a
  // series shown shows its marker again, unless the panel hides it.
  boxes.front()->setChecked(false);
  boxes.front()->setChecked(true);
  QLineSeries* s = panel.keptSeries(runs.front().id, 0);
  ASSERT_TRUE(s->isVisible());
  for (QLegendMarker* m : s->chart()->legend()->markers(s)) EXPECT_FALSE(m->isVisible());
  // An exported figure has no strip: a legend above its charts names every shown run, whole, in
  // rows that wrap at the figure's width (Qt's one-row legends cut all fourteen names).
  const FigureLegend legend = figure.sharedLegend();
  ASSERT_EQ(legend.entries().size(), 14);
  const double width = 900.0;
  const QList<QRectF> rects = legend.layout(width);
  const QFontMetricsF fm(figure.views().front()->chart()->legend()->font());
  std::set<double> legend_rows;
  for (int i = 0; i < 14; ++i) {
    EXPECT_EQ(legend.entries()[i].name, runs[size_t(i)].name);  // in the runs' order
    EXPECT_GE(rects[i].width(), fm.horizontalAdvance(runs[size_t(i)].name)) << i;  // not elided
    EXPECT_GE(rects[i].left(), 0.0);
    EXPECT_LE(rects[i].right(), width);
    for (int j = 0; j < i; ++j) EXPECT_FALSE(rects[i].intersects(rects[j])) << i << " " << j;
    legend_rows.insert(rects[i].top());
  }
  EXPECT_GE(legend_rows.size(), 3u);
  EXPECT_GE(legend.height(width), 3 * fm.height());
  // The export's drawing differs from the window's charts by that legend; the window's legends
  // stay as they were.
  auto exportDiffers = [&] {
    QImage with(1200, 900, QImage::Format_ARGB32), plain(1200, 900, QImage::Format_ARGB32);
    with.fill(Qt::white);
    plain.fill(Qt::white);
    {
      QPainter p(&with);
      panel.renderTo(&p, QRectF(0, 0, 1200, 900));
    }
    for (QLegendMarker* m : s->chart()->legend()->markers(s)) EXPECT_FALSE(m->isVisible());
    {
      QPainter p(&plain);
      for (int i = 0; i < panel.views().size(); ++i) {
        QChartView* v = panel.views()[i];
        v->render(&p, QRectF(0, i * 300.0, 1200, 300), v->viewport()->rect());
      }
    }
    int differ = 0;
    for (int y = 0; y < 900; ++y)
      for (int x = 0; x < 1200; ++x) differ += with.pixel(x, y) != plain.pixel(x, y);
    return differ;
  };
  EXPECT_GT(exportDiffers(), 1000);
  for (int i = 2; i < int(boxes.size()); ++i) boxes[i]->setChecked(false);  // two runs shown
  EXPECT_EQ(panel.sharedLegend().entries().size(), 2);
  for (int i = 0; i < int(boxes.size()); ++i) boxes[i]->setChecked(false);  // none
  EXPECT_TRUE(panel.sharedLegend().isEmpty());
  EXPECT_EQ(exportDiffers(), 0);  // no legend on top: the charts as the window draws them
}

TEST(KeptRunsWindow, DefaultNameListsTheParametersThatDifferFromThePaper) {
  auto w = test::makeWindow(/*paused=*/true);
  Scenario sc = builtinScenario("paper");
  sc.impedance.kt.setConstant(45);
  sc.impedance.dt.setConstant(20);
  runAndKeep(*w, sc, 200);
  EXPECT_EQ(w->keptRuns()->runs().back().name, "Kt=45 Dt=20");
  runAndKeep(*w, builtinScenario("paper"), 100);
  EXPECT_EQ(w->keptRuns()->runs().back().name, "paper");
  // The key K keeps the run too.
  QTest::keyClick(w.get(), Qt::Key_K);
  ASSERT_TRUE(waitUntil([&] { return w->keptRuns()->runs().size() == 3; }));
  sc = builtinScenario("paper");
  sc.impedance.kt = Eigen::Vector2d(45, 90);
  sc.wall.ke = 5000;
  EXPECT_EQ(KeptRuns::defaultName(sc), "Kt=(45, 90) Ke=5000");
}

// A wall dragged from 0.2 m to 0.1148 m records a change per mouse move: the name gives where the
// wall ended, not the drag's first step, so a run kept after a further change is told apart.
TEST(KeptRuns, ADragIsNamedByWhereItEnded) {
  Scenario end = builtinScenario("paper");
  end.wall.x = 0.1148;
  std::vector<ParameterChange> drag;
  double x = 0.2;
  for (double to : {0.1672, 0.14, 0.1148}) drag.push_back({22.37, "wall.x", x, to}), x = to;
  EXPECT_EQ(KeptRuns::defaultName(end, drag).toStdString(), "wall.x 0.2→0.1148 (3 changes)");
  Scenario later = end;
  later.impedance.kt.setConstant(200);
  std::vector<ParameterChange> more = drag;
  more.push_back({23.55, "impedance.kt", 90.0, 200.0});
  EXPECT_EQ(KeptRuns::defaultName(later, more).toStdString(),
            "Kt 90→200 @23.55 s wall.x 0.2→0.1148 (4 changes)");
}

TEST(KeptRunsWindow, MetricsAreCoresRunMetricsAndTheTraceIsWhatTheWindowRecorded) {
  auto w = test::makeWindow(/*paused=*/true);
  const long n = 12000;  // 1.2 s
  runAndKeep(*w, contactScenario(45), n);
  const KeptRun& k = w->keptRuns()->runs().back();
  // The second path: core's single-run metrics of the same scenario, built here.
  Scenario sc = contactScenario(45);
  sc.sim.duration = n * sc.sim.step;
  const RunMetrics ref = runMetrics(sc);
  ASSERT_TRUE(ref.first_contact_s) << "the test run must reach the wall";
  EXPECT_GT(ref.peak_force_n, 0.0);
  expectSameMetrics(k.metrics, ref);
  // The trace: the recorded rows, one per ms.
  ASSERT_EQ(k.points->size(), w->recorded().size());
  for (size_t i = 0; i < k.points->size(); ++i) {
    const Snapshot& s = w->recorded()[i];
    const OverlayPoint& p = (*k.points)[i];
    ASSERT_EQ(p.t, s.t);
    ASSERT_EQ(p.x, float(s.x(0)));
    ASSERT_EQ(p.y, float(s.x(1)));
    ASSERT_EQ(p.force, float(s.f.norm()));
  }
}

// A run paused between two rows (1 ms apart) is kept to the step the clock shows: 1.2345 s, not
// the last row's 1.234 s; its metrics are those of the headless run of that length.
TEST(KeptRunsWindow, ARunIsKeptToItsLatestStepNotItsLastRow) {
  auto w = test::makeWindow(/*paused=*/true);
  const Scenario sc = contactScenario(45);
  ASSERT_TRUE(w->loadScenario(sc));
  w->runner().stepBy(12345);
  ASSERT_TRUE(waitUntil([&] {
    settle(*w);
    return w->runner().status().latest_k == 12345;
  }));
  w->keepRun();
  ASSERT_TRUE(waitUntil([&] { return w->keptRuns()->runs().size() == 1; }));
  const KeptRun& kept = w->keptRuns()->runs()[0];
  EXPECT_DOUBLE_EQ(kept.length_s, 1.2345);
  Scenario headless = sc;
  headless.sim.duration = 1.2345;
  Simulator sim(headless);
  RunOptions opts;
  expectSameMetrics(kept.metrics, runToEnd(sim, opts).metrics);
}

// The live run goes on past sim.duration, so two kept runs may cover different times: the table
// shows each run's length, the window's clock when it was kept (its last recorded row).
TEST(KeptRunsWindow, TheTableShowsEachRunsLength) {
  auto w = test::makeWindow(/*paused=*/true);
  std::vector<double> kept_at;
  for (long n : {5000L, 12000L}) {
    runAndKeep(*w, contactScenario(45), n);
    kept_at.push_back(w->recorded().back().t);
  }
  EXPECT_DOUBLE_EQ(kept_at[0], 0.5);  // the steps asked for, 1e-4 s each
  EXPECT_DOUBLE_EQ(kept_at[1], 1.2);
  RunsTable* t = w->runsTable();
  t->view()->sortByColumn(-1, Qt::AscendingOrder);
  const int col = t->columnOf("length_s");
  ASSERT_EQ(col, RunsTable::kLengthColumn);
  QSortFilterProxyModel* m = t->proxy();
  EXPECT_EQ(m->headerData(col, Qt::Horizontal).toString(), "length\n[s]");
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(w->keptRuns()->find(t->idAtRow(r))->length_s, kept_at[size_t(r)]) << r;
    EXPECT_EQ(m->index(r, col).data().toString(), QString::number(kept_at[size_t(r)], 'f', 2));
  }
  // The same names (nothing else differs), told apart by their lengths; sorting by it.
  EXPECT_EQ(w->keptRuns()->runs()[0].name, w->keptRuns()->runs()[1].name);
  t->view()->sortByColumn(col, Qt::DescendingOrder);
  EXPECT_EQ(m->index(0, col).data().toString(), "1.20");
  EXPECT_EQ(m->index(1, col).data().toString(), "0.50");
}

TEST(KeptRunsWindow, KeepAtEachSliderReleaseIsAnOptionOffByDefault) {
  auto w = test::makeWindow(/*paused=*/true);
  ASSERT_TRUE(w->autoKeepAction()->isCheckable());
  EXPECT_FALSE(w->autoKeepAction()->isChecked());
  w->runner().stepBy(100);
  ASSERT_TRUE(waitUntil([&] {
    settle(*w);
    return !w->recorded().empty() && w->recorded().back().step == 100;
  }));
  QSlider* kt = w->parameters()->kt()->slider();
  emit kt->sliderReleased();
  EXPECT_EQ(w->keptRuns()->pending(), 0);  // off: nothing kept
  w->autoKeepAction()->setChecked(true);
  QString failure;
  QObject::connect(w->keptRuns(), &KeptRuns::failed, [&](const QString& m) { failure = m; });
  emit kt->sliderReleased();
  EXPECT_EQ(w->keptRuns()->pending(), 1);
  ASSERT_TRUE(waitUntil([&] { return w->keptRuns()->runs().size() == 1 || !failure.isEmpty(); }));
  EXPECT_EQ(failure.toStdString(), "");
  // The speed slider is not a parameter of the run.
  emit w->parameters()->speed()->slider()->sliderReleased();
  EXPECT_EQ(w->keptRuns()->pending(), 0);
}

TEST(KeptRunsTableLayout, EveryColumnFitsThePaneAtTheDefaultWindowSize) {
  // The window at 1600 × 1000, as the fixture opens it, with the run kept as it is: the name, its
  // length and all seven metrics are in view, with no horizontal scrolling.
  auto w = test::makeWindow(/*paused=*/true);
  RunsTable* t = w->runsTable();
  QHeaderView* h = t->view()->horizontalHeader();
  auto expectFits = [&](const char* what) {
    // Once the layout has settled: a section resized posts the view's next layout pass, which a
    // loaded machine may not have run after one processEvents().
    waitUntil(
        [&] {
          QApplication::processEvents();
          return t->view()->horizontalScrollBar()->maximum() == 0;
        },
        3000);
    int total = 0;
    std::ostringstream sizes;
    for (int c = 0; c < h->count(); ++c) {
      total += h->sectionSize(c);
      sizes << ' ' << h->sectionSize(c);
    }
    EXPECT_EQ(t->view()->horizontalScrollBar()->maximum(), 0)
        << what << ": columns " << total << " px in a viewport of "
        << t->view()->viewport()->width() << " px:" << sizes.str();
  };
  Experiment e{builtinScenario("paper"), {}};
  e.scenario.sim.duration = 0.5;
  w->keptRuns()->keep(e);
  ASSERT_TRUE(waitUntil([&] { return w->keptRuns()->runs().size() == 1; }));
  QApplication::processEvents();
  ASSERT_EQ(h->count(), 2 + int(KeptRuns::metricColumns().size()));
  EXPECT_EQ(t->columnOf("length_s"), RunsTable::kLengthColumn);
  expectFits("paper");
  // A long name (a run with changes) elides, at the width a name of two gains needs, rather than
  // push the metrics out of view by its whole length; the tooltip has it whole.
  const QString long_name = "Kt 90→45 @10.56 s Ke 2000→5000 @11.20 s +2 changes";
  w->keptRuns()->keep(e, long_name);
  ASSERT_TRUE(waitUntil([&] { return w->keptRuns()->runs().size() == 2; }));
  QApplication::processEvents();
  const QFontMetrics fm = t->view()->fontMetrics();
  EXPECT_LT(h->sectionSize(RunsTable::kRunColumn), fm.horizontalAdvance(long_name));
  EXPECT_GE(h->sectionSize(RunsTable::kRunColumn), fm.horizontalAdvance("Kt=1000 Dt=20"));
  EXPECT_TRUE(t->proxy()
                  ->index(1, RunsTable::kRunColumn)
                  .data(Qt::ToolTipRole)
                  .toString()
                  .startsWith("Kt 90→45 @10.56 s Ke 2000→5000 @11.20 s +2 changes\n"));
}

// The review's case: run past the impact, scrub back, type Kt = 45, resume, keep. The impact was
// the Kt = 90 run's, so the name says the change and its time, and the Kt column marks the value
// at the end as changed. A run kept beside it without changes is named and shown as before.
TEST(KeptRunsWindow, AGainChangedDuringTheRunIsInItsNameAndMarkedInTheTable) {
  auto w = test::makeWindow(/*paused=*/true);
  auto stepTo = [&](long n, long last) {
    w->runner().stepBy(n);
    return waitUntil([&] {
      settle(*w);
      return !w->recorded().empty() && w->recorded().back().step == last;
    });
  };
  const Scenario sc = contactScenario(90);  // contact at 0.5 s
  ASSERT_EQ(sc.sim.step, 1e-4);
  ASSERT_TRUE(w->loadScenario(sc));
  ASSERT_TRUE(stepTo(9600, 9600));        // 0.96 s
  emit w->timelineBar()->scrubbed(6006);  // back to 0.6006 s, after the impact
  settle(*w);
  w->parameters()->kt()->field()->setValue(45.0);  // typed: a branch at step 6006
  settle(*w);
  ASSERT_TRUE(stepTo(5994, 12000));  // to 1.2 s, a row of the recorder's (one per ms)
  w->keepRun();
  ASSERT_TRUE(waitUntil([&] { return w->keptRuns()->runs().size() == 1; }));
  runAndKeep(*w, contactScenario(45), 12000);  // the same final Kt, unchanged throughout
  ASSERT_EQ(w->keptRuns()->runs().size(), 2u);
  const KeptRun& changed = w->keptRuns()->runs()[0];
  const KeptRun& plain = w->keptRuns()->runs()[1];
  // contactScenario's start, 1 cm from the wall, is a parameter too; 6006 steps of 1e-4 s.
  EXPECT_EQ(changed.name.toStdString(), "trajectory.x0=0.19 Kt 90→45 @0.60 s");
  EXPECT_EQ(plain.name.toStdString(), "Kt=45 trajectory.x0=0.19");
  ASSERT_EQ(changed.changes.size(), 1u);
  EXPECT_EQ(changed.changes[0].t, 0.6006);
  EXPECT_TRUE(plain.changes.empty());
  EXPECT_DOUBLE_EQ(changed.length_s, 1.2);
  EXPECT_EQ(changed.final_values.impedance.kt(0), 45.0);

  RunsTable* t = w->runsTable();
  QSortFilterProxyModel* m = t->proxy();
  t->view()->sortByColumn(-1, Qt::AscendingOrder);
  const int kt = t->columnOf("impedance.kt");
  ASSERT_GE(kt, RunsTable::kFirstParameterColumn);
  EXPECT_EQ(m->index(0, kt).data().toString(), "45*");
  const QString tip = m->index(0, kt).data(Qt::ToolTipRole).toString();
  EXPECT_TRUE(tip.contains("90 → 45 at 0.6006 s")) << tip.toStdString();
  EXPECT_TRUE(m->index(0, RunsTable::kRunColumn)
                  .data(Qt::ToolTipRole)
                  .toString()
                  .contains("Kt 90 → 45 at 0.6006 s"));
  EXPECT_EQ(m->index(1, kt).data().toString(), "45");
  EXPECT_FALSE(m->index(1, kt).data(Qt::ToolTipRole).isValid());
  EXPECT_EQ(m->index(0, kt).data(Qt::UserRole).toDouble(), 45.0);  // sorts by the value
}

// Several changes: each parameter from its start to its end value, and how many changes in all
// (two runs kept from one session differ by where they ended); a parameter set from the start stays
// "Dt=20"; a change back to the paper's value still gets its column. A change before the run's
// last reset is its initial value: the run, and its length, start at the reset.
TEST(KeptRunsWindow, SeveralChangesAndAChangeBeforeAResetAreNamedAsTheyActed) {
  auto w = test::makeWindow(/*paused=*/true);
  auto set = [](long step, std::vector<std::pair<std::string, nlohmann::json>> v) {
    Event e = Event::assign(std::move(v));
    e.step = step;
    return e;
  };
  const double paper_ke = builtinScenario("paper").wall.ke;
  ASSERT_NE(paper_ke, 5000.0);
  Experiment several{contactScenario(90), {}};
  several.scenario.impedance.dt.setConstant(20);
  several.events = {set(3000, {{"impedance.kt", 45}}),
                    set(6000, {{"impedance.kt", 30}, {"wall.ke", 5000}}),
                    set(9000, {{"wall.ke", paper_ke}})};
  Experiment reset_after{contactScenario(90), {set(3000, {{"impedance.kt", 45}})}};
  Event reset = Event::reset();
  reset.step = 5000;
  reset_after.events.push_back(reset);
  w->keptRuns()->keep(several);
  w->keptRuns()->keep(reset_after);
  ASSERT_TRUE(waitUntil([&] { return w->keptRuns()->runs().size() == 2; }));
  const KeptRun& a = w->keptRuns()->runs()[0];
  const KeptRun& b = w->keptRuns()->runs()[1];
  // Kt 90 → 45 → 30 and Ke 2000 → 5000 → back to 2000: each parameter from its start to its end.
  EXPECT_EQ(a.name.toStdString(), "Dt=20 trajectory.x0=0.19 Kt 90→30 Ke 2000→…→2000 (4 changes)");
  ASSERT_EQ(a.changes.size(), 4u);
  EXPECT_EQ(b.name.toStdString(), "Kt=45 trajectory.x0=0.19");
  EXPECT_TRUE(b.changes.empty());
  EXPECT_NEAR(b.length_s, (12000 - 5000) * 1e-4, 1e-9);  // since the reset

  RunsTable* t = w->runsTable();
  QSortFilterProxyModel* m = t->proxy();
  t->view()->sortByColumn(-1, Qt::AscendingOrder);
  const int kt = t->columnOf("impedance.kt"), ke = t->columnOf("wall.ke"),
            dt = t->columnOf("impedance.dt");
  ASSERT_GE(ke, 0);  // back at the paper's value at the end, but it changed
  EXPECT_EQ(m->index(0, kt).data().toString(), "30*");
  EXPECT_EQ(m->index(0, kt).data(Qt::ToolTipRole).toString(),
            "Kt changed during the run (the metrics cover both values):\n"
            "90 → 45 at 0.3 s\n45 → 30 at 0.6 s");
  EXPECT_EQ(m->index(0, ke).data().toString(), KeptRuns::valueText(paper_ke) + "*");
  EXPECT_TRUE(m->index(0, ke).data(Qt::ToolTipRole).toString().contains("5000 → "));
  EXPECT_EQ(m->index(0, dt).data().toString(), "20");
  EXPECT_EQ(m->index(1, kt).data().toString(), "45");
  EXPECT_EQ(m->index(1, ke).data().toString(), KeptRuns::valueText(paper_ke));
}

class KeptRunsTable : public ::testing::Test {
 protected:
  void SetUp() override {
    w_ = test::makeWindow(/*paused=*/true);
    for (double kt : {9.0, 300.0, 45.0, 1000.0}) {
      Experiment e{contactScenario(kt), {}};
      w_->keptRuns()->keep(e);
    }
    ASSERT_TRUE(waitUntil([&] { return w_->keptRuns()->runs().size() == 4; }));
  }
  std::unique_ptr<MainWindow> w_;
};

TEST_F(KeptRunsTable, SortingByAMetricOrdersRowsNumerically) {
  RunsTable* t = w_->runsTable();
  QSortFilterProxyModel* m = t->proxy();
  ASSERT_EQ(m->rowCount(), 4);
  for (const char* metric : {"peak_force_n", "max_penetration_m", "overshoot_n"}) {
    const int col = t->columnOf(metric);
    ASSERT_GE(col, 0) << metric;
    for (Qt::SortOrder order : {Qt::AscendingOrder, Qt::DescendingOrder}) {
      t->view()->sortByColumn(col, order);
      std::vector<double> shown, expect;
      for (int r = 0; r < 4; ++r)
        shown.push_back(metricValue(w_->keptRuns()->find(t->idAtRow(r))->metrics, metric).value());
      for (const KeptRun& k : w_->keptRuns()->runs())
        expect.push_back(metricValue(k.metrics, metric).value());
      std::sort(expect.begin(), expect.end());
      if (order == Qt::DescendingOrder) std::reverse(expect.begin(), expect.end());
      EXPECT_EQ(shown, expect) << metric;
    }
  }
  // The parameter column sorts by value too: 9 < 45 < 300 < 1000 (as text 1000 < 300 < 45 < 9).
  const int kt = t->columnOf("impedance.kt");
  ASSERT_GE(kt, 0);
  t->view()->sortByColumn(kt, Qt::AscendingOrder);
  std::vector<double> kts;
  for (int r = 0; r < 4; ++r)
    kts.push_back(w_->keptRuns()->find(t->idAtRow(r))->final_values.impedance.kt(0));
  EXPECT_EQ(kts, (std::vector<double>{9, 45, 300, 1000}));
}

// The header's menu shows and hides columns, so a narrow pane need not scroll sideways: a hidden
// column stays hidden when the columns change (a run kept with another parameter), a table that
// remembers its columns (the program's, with settings) gives them to the next session's, and the
// table's CSV keeps every column. A window without settings (this test's) leaves them alone.
TEST_F(KeptRunsTable, AColumnHiddenStaysHiddenAndTheCsvKeepsIt) {
  struct RestoreSettings {  // the settings are the user's: leave them as they were
    QStringList before = AppSettings().hiddenRunColumns();
    ~RestoreSettings() { AppSettings().setHiddenRunColumns(before); }
  } restore;
  AppSettings().setHiddenRunColumns({});
  RunsTable* t = w_->runsTable();
  const int overshoot = t->columnOf("overshoot_n"), kt = t->columnOf("impedance.kt");
  ASSERT_GE(overshoot, 0);
  EXPECT_EQ(t->keyOf(overshoot), "overshoot_n");
  EXPECT_EQ(t->keyOf(RunsTable::kLengthColumn), "length_s");
  EXPECT_EQ(t->keyOf(kt), "impedance.kt");
  EXPECT_EQ(t->keyOf(RunsTable::kRunColumn), "");
  EXPECT_FALSE(t->view()->isColumnHidden(overshoot));
  const int before = t->view()->horizontalHeader()->length();

  t->setColumnShown("overshoot_n", false);
  t->setColumnShown("length_s", false);
  EXPECT_TRUE(t->view()->isColumnHidden(overshoot));
  EXPECT_TRUE(t->view()->isColumnHidden(RunsTable::kLengthColumn));
  EXPECT_FALSE(t->columnShown("overshoot_n"));
  EXPECT_TRUE(t->columnShown("peak_force_n"));
  EXPECT_LT(t->view()->horizontalHeader()->length(), before);
  EXPECT_TRUE(AppSettings().hiddenRunColumns().isEmpty());  // this window uses no settings

  // A run with another parameter adds a column before the metrics: overshoot moves, and stays
  // hidden by its key.
  Experiment e{contactScenario(90.0), {}};
  e.scenario.impedance.dt.setConstant(20.0);
  w_->keptRuns()->keep(e);
  ASSERT_TRUE(waitUntil([&] { return w_->keptRuns()->runs().size() == 5; }));
  ASSERT_GE(t->columnOf("impedance.dt"), 0);
  EXPECT_EQ(t->columnOf("overshoot_n"), overshoot + 1);
  EXPECT_TRUE(t->view()->isColumnHidden(t->columnOf("overshoot_n")));
  EXPECT_FALSE(t->view()->isColumnHidden(overshoot));  // what is there now: another metric
  EXPECT_TRUE(t->view()->isColumnHidden(RunsTable::kLengthColumn));

  // A table that remembers: what it hides, the next session's table hides.
  QAction keep, auto_keep;
  {
    RunsTable program(w_->keptRuns(), &keep, &auto_keep, nullptr, /*remember_columns=*/true);
    EXPECT_TRUE(program.columnShown("overshoot_n"));
    program.setColumnShown("overshoot_n", false);
    program.setColumnShown("length_s", false);
    EXPECT_EQ(AppSettings().hiddenRunColumns(), (QStringList{"length_s", "overshoot_n"}));
  }
  RunsTable next(w_->keptRuns(), &keep, &auto_keep, nullptr, /*remember_columns=*/true);
  EXPECT_FALSE(next.columnShown("overshoot_n"));
  EXPECT_FALSE(next.columnShown("length_s"));
  EXPECT_TRUE(next.columnShown("impedance.dt"));
  next.setColumnShown("overshoot_n", true);
  next.setColumnShown("length_s", true);
  EXPECT_TRUE(AppSettings().hiddenRunColumns().isEmpty());

  // The CSV has them all.
  QTemporaryDir dir;
  w_->exportRun({dir.path(), "k", 400, false, false, false, false});
  std::ifstream in((dir.path() + "/k-runs.csv").toStdString());
  std::string header;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_NE(header.find(",overshoot_n,"), std::string::npos) << header;
  EXPECT_NE(header.find(",length_s,"), std::string::npos) << header;

  t->setColumnShown("overshoot_n", true);
  EXPECT_FALSE(t->view()->isColumnHidden(t->columnOf("overshoot_n")));
}

// The XY path draws each kept run's end-effector path under the live one, in its colour and named
// in its legend: every point drawn is one of the run's own points, a point each 0.1 mm moved and
// the last; its check box hides it, and the export's XY figure names it.
TEST_F(KeptRunsTable, TheXyPathDrawsTheKeptRunsPaths) {
  XyPathPlot* xy = w_->xyPath();
  const KeptRun& run = w_->keptRuns()->runs()[1];  // Kt = 300
  const std::vector<OverlayPoint>& pts = *run.points;
  ASSERT_GT(pts.size(), 1000u);
  const QList<QPointF> path = xy->keptPath(run.id);
  ASSERT_GE(path.size(), 10);
  size_t next = 0;  // the points drawn are the run's, in its order
  for (int i = 0; i < path.size(); ++i) {
    while (next < pts.size() &&
           (pts[next].x != float(path[i].x()) || pts[next].y != float(path[i].y())))
      ++next;
    ASSERT_LT(next, pts.size()) << "point " << i << " is not one of the run's";
    if (i > 0 && i + 1 < path.size()) {
      EXPECT_GE(std::hypot(path[i].x() - path[i - 1].x(), path[i].y() - path[i - 1].y()),
                XyPathPlot::kInitialSpacing * (1 - 1e-6));
    }
  }
  EXPECT_EQ(path.back(), QPointF(pts.back().x, pts.back().y));
  auto named = [&] {
    for (const auto& e : xy->legend(QRectF(0, 0, 800, 600)))
      if (e.name == run.name) return true;
    return false;
  };
  EXPECT_TRUE(named());
  QTemporaryDir dir;
  w_->exportRun({dir.path(), "k", 800, false, true, true, false});
  EXPECT_TRUE(test::readAll(dir.filePath("k-xy.svg")).contains(run.name.toUtf8()));

  w_->keptRuns()->setVisible(run.id, false);
  EXPECT_TRUE(xy->keptPath(run.id).isEmpty());
  EXPECT_FALSE(named());
  w_->keptRuns()->setVisible(run.id, true);
  EXPECT_EQ(xy->keptPath(run.id), path);
  const int id = run.id;  // run goes with it
  w_->keptRuns()->remove(id);
  EXPECT_TRUE(xy->keptPath(id).isEmpty());
}

TEST_F(KeptRunsTable, ExportedCsvHoldsTheMetrics) {
  QTemporaryDir dir;
  ExportRequest req{dir.path(), "k", 400, true, false, false, false};
  const QStringList files = w_->exportRun(req);
  ASSERT_TRUE(files.contains(dir.path() + "/k-runs.csv")) << files.join(", ").toStdString();
  std::ifstream in((dir.path() + "/k-runs.csv").toStdString());
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> header = splitCsv(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  ASSERT_TRUE(col.count("name") && col.count("impedance.kt") && col.count("length_s"));
  int rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsv(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    const KeptRun& k = w_->keptRuns()->runs()[rows++];
    EXPECT_EQ(f[col["name"]], k.name.toStdString());
    EXPECT_EQ(std::stod(f[col["impedance.kt"]]), k.final_values.impedance.kt(0));
    EXPECT_EQ(std::stod(f[col["length_s"]]), k.length_s);
    EXPECT_NEAR(k.length_s, contactScenario(0).sim.duration, 1e-9);  // kept whole
    for (const std::string& m : KeptRuns::metricColumns()) {
      ASSERT_TRUE(col.count(m)) << m;
      const double v = metricValue(k.metrics, m).value();
      if (std::isnan(v))
        EXPECT_EQ(f[col[m]], "") << m;
      else
        EXPECT_EQ(std::stod(f[col[m]]), v) << m;  // shortest round-trip: exact
    }
  }
  EXPECT_EQ(rows, 4);
}

TEST_F(KeptRunsTable, SaveAndOpenRestoreTheKeptRuns) {
  w_->keptRuns()->rename(w_->keptRuns()->runs()[1].id, "stiff one");
  QTemporaryDir dir;
  const QString path = dir.path() + "/s.json";
  writeFileAtomically(path.toStdString(), w_->scenarioFileText());
  auto w2 = test::makeWindow(/*paused=*/true);
  QString err;
  ASSERT_TRUE(w2->openScenarioFile(path, &err)) << err.toStdString();
  ASSERT_TRUE(waitUntil([&] { return w2->keptRuns()->runs().size() == 4; }));
  for (size_t i = 0; i < 4; ++i) {
    const KeptRun &a = w_->keptRuns()->runs()[i], &b = w2->keptRuns()->runs()[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(scenarioToText(a.experiment.scenario), scenarioToText(b.experiment.scenario));
    expectSameMetrics(a.metrics, b.metrics);
  }
  EXPECT_EQ(w2->keptRuns()->runs()[1].name, "stiff one");
}

TEST_F(KeptRunsTable, HidingAKeptRunHidesItsSeries) {
  RunsTable* t = w_->runsTable();
  t->view()->sortByColumn(-1, Qt::AscendingOrder);
  const int id = t->idAtRow(2), other = t->idAtRow(0);
  const int charts = int(w_->plots()->views().size());
  ASSERT_GE(charts, 3);
  for (int c = 0; c < charts; ++c) {
    ASSERT_NE(w_->plots()->keptSeries(id, c), nullptr);
    EXPECT_TRUE(w_->plots()->keptSeries(id, c)->isVisible());
  }
  // Untick its box in the table.
  QSortFilterProxyModel* m = t->proxy();
  ASSERT_TRUE(m->setData(m->index(2, RunsTable::kRunColumn), Qt::Unchecked, Qt::CheckStateRole));
  for (int c = 0; c < charts; ++c) {
    EXPECT_FALSE(w_->plots()->keptSeries(id, c)->isVisible()) << c;
    EXPECT_TRUE(w_->plots()->keptSeries(other, c)->isVisible()) << c;
  }
  EXPECT_FALSE(w_->keptRuns()->find(id)->visible);
  // Removing a run removes its series.
  w_->keptRuns()->remove(id);
  EXPECT_EQ(w_->plots()->keptSeries(id, 0), nullptr);
  EXPECT_EQ(t->proxy()->rowCount(), 3);
}

TEST_F(KeptRunsTable, MalformedKeptRunsInAFileAreRefused) {
  QTemporaryDir dir;
  const QString path = dir.path() + "/bad.json";
  std::ofstream(path.toStdString())
      << R"({"impedance": {"kt": 45}, "kept_runs": [{"name": "a", "set": {"wall.ke": -1}}]})";
  const std::string before = scenarioToText(w_->runner().scenario());
  QString err;
  EXPECT_FALSE(w_->openScenarioFile(path, &err));
  EXPECT_TRUE(err.contains("kept_runs[0].set")) << err.toStdString();
  EXPECT_EQ(w_->keptRuns()->runs().size(), 4u);  // nothing changed
  EXPECT_EQ(scenarioToText(w_->runner().scenario()), before);
}

}  // namespace
}  // namespace implab::ui
