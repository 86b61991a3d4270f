// Reference curves in the desktop program and the XY path plot, offscreen.
//
// Reference: a CSV written here from a headless run of the same scenario (the GUI's rows are that
// run's rows), x shifted by +1 mm and y by +2 mm/s · t, so run − reference is −1 mm at every time
// (RMS = max = 1 mm) and −0.002·t in y (RMS = 0.002·√(Σt²/N), max = 0.002·t_last over the times
// inside the run), computed here from the times written. Renamed columns through the mapping
// dialog give the same figures; a non-increasing time is refused with its reason and changes
// nothing. XY path: its points are the recorded rows' X, the wall's face lies on the scenario's
// wall line, the reach radius is l1 + l2, and a metre is as many pixels across as up.
#include <gtest/gtest.h>

#include <QFile>
#include <QTemporaryDir>
#include <QtCharts/QLineSeries>
#include <cmath>
#include <cstdio>

#include "implab/run.h"
#include "plot_panel.h"
#include "reference_mapping_dialog.h"
#include "reference_panel.h"
#include "test_support.h"
#include "window_fixture.h"
#include "xy_path_plot.h"

namespace implab::ui {
namespace {

using test::settle;
using test::steps;

constexpr double kTol = 1e-12;
constexpr double kOffset = 0.001;  // x_ref = x + 1 mm [m]
constexpr double kSlope = 0.002;   // y_ref = y + 0.002·t [m/s]

// The paper scenario's rows from a headless run, one per millisecond, to t_end.
std::vector<Snapshot> headlessRows(double t_end) {
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = t_end;
  return implab::test::runRows(sc);
}

// A reference every other millisecond from the headless rows: x + kOffset, y + kSlope·t.
void writeReference(const QString& path, const std::vector<Snapshot>& rows, const char* header) {
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  QByteArray text = QByteArray(header) + "\n";
  char line[160];
  for (size_t i = 0; i < rows.size(); i += 2) {
    const Snapshot& s = rows[i];
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", s.t, s.x(0) + kOffset,
                  s.x(1) + kSlope * s.t);
    text += line;
  }
  f.write(text);
}

// The hand computation over the reference times up to t_last (the run's span).
struct Expected {
  long n = 0;
  double y_rms = 0, y_max = 0;
};
Expected expected(const std::vector<Snapshot>& rows, double t_last) {
  Expected e;
  double sum = 0;
  for (size_t i = 0; i < rows.size(); i += 2) {
    if (rows[i].t > t_last + 1e-12) break;
    ++e.n;
    sum += std::pow(kSlope * rows[i].t, 2);
    e.y_max = kSlope * rows[i].t;
  }
  e.y_rms = std::sqrt(sum / double(e.n));
  return e;
}

void expectFigures(const ReferencePanel& panel, const Expected& want) {
  const std::vector<ColumnError> errs = panel.errors();
  ASSERT_EQ(errs.size(), 2u);
  EXPECT_EQ(errs[0].quantity, RefQuantity::kX);
  EXPECT_EQ(errs[0].samples, want.n);
  EXPECT_NEAR(errs[0].rms, kOffset, kTol);
  EXPECT_NEAR(errs[0].max, kOffset, kTol);
  EXPECT_EQ(errs[1].quantity, RefQuantity::kY);
  EXPECT_EQ(errs[1].samples, want.n);
  EXPECT_NEAR(errs[1].rms, want.y_rms, kTol);
  EXPECT_NEAR(errs[1].max, want.y_max, kTol);
}

TEST(ReferenceGui, OffsetAndRampGiveTheHandComputedFiguresAsTheRunProceeds) {
  QTemporaryDir dir;
  const std::vector<Snapshot> rows = headlessRows(0.6);
  const QString path = dir.filePath("ref.csv");
  writeReference(path, rows, "t,x,y");

  auto w = test::makeWindow(/*paused=*/true);
  steps(*w, 2000);  // 0.2 s
  ReferencePanel* panel = w->referencePanel();
  ASSERT_TRUE(panel->load(path)) << panel->refusal().toStdString();
  EXPECT_TRUE(panel->isVisibleTo(w.get()));
  expectFigures(*panel, expected(rows, w->recorded().back().t));
  EXPECT_TRUE(panel->figuresText().contains("x: RMS 0.001 m, max 0.001 m"))
      << panel->figuresText().toStdString();

  // The run goes on: the figures follow it (the throttle waived).
  steps(*w, 3000);
  panel->compareWith(w->recorded(), /*force=*/true);
  EXPECT_NEAR(w->recorded().back().t, 0.5, 1e-9);
  expectFigures(*panel, expected(rows, 0.5));

  // Dashed "reference" series over X and Y, holding the reference's values.
  const QList<QLineSeries*> series = w->plots()->referenceSeries();
  ASSERT_EQ(series.size(), 2);
  w->plots()->refresh();
  for (QLineSeries* s : series) {
    EXPECT_EQ(s->name(), "reference");
    const Qt::PenStyle style = s->pen().style();  // dashed (a longer pattern than DashLine's)
    EXPECT_TRUE(style == Qt::DashLine || style == Qt::CustomDashLine) << int(style);
    EXPECT_GT(s->count(), 10);
  }
  const QPointF p = series[0]->at(0);  // the first reference point shown: x + 1 mm at its time
  auto row =
      std::find_if(rows.begin(), rows.end(), [&](const Snapshot& s) { return s.t == p.x(); });
  ASSERT_NE(row, rows.end());
  EXPECT_NEAR(p.y(), row->x(0) + kOffset, kTol);

  panel->clear();
  EXPECT_TRUE(w->plots()->referenceSeries().isEmpty());
  EXPECT_FALSE(panel->hasReference());
  EXPECT_FALSE(panel->isVisibleTo(w.get()));
}

TEST(ReferenceGui, MappedColumnsGiveTheSameFiguresAsStandardNames) {
  QTemporaryDir dir;
  const std::vector<Snapshot> rows = headlessRows(0.3);
  const QString standard = dir.filePath("standard.csv"), renamed = dir.filePath("renamed.csv");
  writeReference(standard, rows, "t,x,y");
  writeReference(renamed, rows, "time_s,ee_x,ee_y");

  QFile f(renamed);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QByteArray text = f.readAll();
  const std::vector<std::string> names = csvColumnNames(text.toStdString());
  EXPECT_FALSE(ReferencePanel::hasStandardNames(names));
  QStringList cols;
  for (const std::string& n : names) cols << QString::fromStdString(n);
  ReferenceMappingDialog dlg("renamed.csv", cols, QString::fromUtf8(text));
  // Guessed from the names.
  EXPECT_EQ(dlg.column(0), "time_s");
  EXPECT_EQ(dlg.column(1), "ee_x");
  EXPECT_EQ(dlg.column(2), "ee_y");
  EXPECT_EQ(dlg.column(3), "");
  EXPECT_EQ(dlg.column(4), "");
  // OK is refused without a time column, then without any data column.
  dlg.setColumn(0, "");
  dlg.accept();
  EXPECT_NE(dlg.result(), QDialog::Accepted);
  EXPECT_TRUE(dlg.message().contains("time column")) << dlg.message().toStdString();
  dlg.setColumn(0, "time_s");
  dlg.setColumn(1, "");
  dlg.setColumn(2, "");
  dlg.accept();
  EXPECT_NE(dlg.result(), QDialog::Accepted);
  EXPECT_TRUE(dlg.message().contains("data column")) << dlg.message().toStdString();
  dlg.setColumn(1, "ee_x");
  dlg.setColumn(2, "ee_y");
  dlg.accept();
  EXPECT_EQ(dlg.result(), QDialog::Accepted);
  EXPECT_TRUE(dlg.message().isEmpty());

  auto w = test::makeWindow(/*paused=*/true);
  steps(*w, 2500);
  ReferencePanel* panel = w->referencePanel();
  ASSERT_TRUE(panel->load(renamed, dlg.map())) << panel->refusal().toStdString();
  const std::vector<ColumnError> mapped = panel->errors();
  expectFigures(*panel, expected(rows, w->recorded().back().t));
  ASSERT_TRUE(panel->load(standard)) << panel->refusal().toStdString();
  const std::vector<ColumnError> named = panel->errors();
  ASSERT_EQ(mapped.size(), named.size());
  for (size_t c = 0; c < named.size(); ++c) {
    EXPECT_EQ(mapped[c].quantity, named[c].quantity);
    EXPECT_EQ(mapped[c].samples, named[c].samples);
    EXPECT_EQ(mapped[c].rms, named[c].rms);
    EXPECT_EQ(mapped[c].max, named[c].max);
  }
  // The renamed file without the map: core's names are not there, and it says so.
  EXPECT_FALSE(panel->load(renamed));
  EXPECT_TRUE(panel->refusal().contains("no time column")) << panel->refusal().toStdString();
}

TEST(ReferenceGui, NonIncreasingTimeIsRefusedWithItsReasonAndChangesNothing) {
  QTemporaryDir dir;
  const QString good = dir.filePath("good.csv"), bad = dir.filePath("bad.csv");
  writeReference(good, headlessRows(0.1), "t,x,y");
  QFile f(bad);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write("t,x\n0.0,0.1\n0.002,0.1\n0.002,0.1\n0.004,0.1\n");
  f.close();

  auto w = test::makeWindow(/*paused=*/true);
  steps(*w, 1000);
  ReferencePanel* panel = w->referencePanel();
  // With no reference yet: refused, still none.
  EXPECT_FALSE(panel->load(bad));
  EXPECT_TRUE(panel->refusal().contains("not strictly increasing at line 4"))
      << panel->refusal().toStdString();
  EXPECT_FALSE(panel->hasReference());
  EXPECT_TRUE(w->plots()->referenceSeries().isEmpty());
  EXPECT_TRUE(panel->isVisibleTo(w.get()));  // the reason shows

  ASSERT_TRUE(panel->load(good));
  EXPECT_TRUE(panel->refusal().isEmpty());
  const std::vector<ColumnError> before = panel->errors();
  const size_t rows_before = panel->reference()->t.size();
  EXPECT_FALSE(panel->load(bad));
  EXPECT_TRUE(panel->refusal().contains("not strictly increasing"));
  ASSERT_TRUE(panel->hasReference());
  EXPECT_EQ(panel->reference()->t.size(), rows_before);
  EXPECT_EQ(panel->errors().size(), before.size());
  EXPECT_EQ(panel->errors()[0].rms, before[0].rms);
  EXPECT_EQ(w->plots()->referenceSeries().size(), 2);
}

TEST(XyPath, HoldsTheRecordedPathWallFaceAndReachCircleWithEqualScales) {
  auto w = test::makeWindow(/*paused=*/true);
  w->showXyPath();
  steps(*w, 60000);  // 6 s: into the wall and along it
  XyPathPlot* xy = w->xyPath();
  const std::deque<Snapshot>& rows = w->recorded();
  const QList<QPointF> path = xy->path(XyPathPlot::Track::kX);
  const QList<double> times = xy->pathTimes();
  ASSERT_EQ(path.size(), times.size());
  ASSERT_GT(path.size(), 20);
  EXPECT_LT(size_t(path.size()), rows.size());  // decimated
  EXPECT_EQ(times.front(), rows.front().t);
  EXPECT_EQ(times.back(), rows.back().t);  // the latest sample always drawn
  // Every point is a recorded row's X (and Pd, Pr), exactly.
  const QList<QPointF> pd = xy->path(XyPathPlot::Track::kPd);
  size_t r = 0;
  for (int i = 0; i < path.size(); ++i) {
    while (r < rows.size() && rows[r].t < times[i]) ++r;
    ASSERT_LT(r, rows.size());
    ASSERT_EQ(rows[r].t, times[i]);
    EXPECT_EQ(path[i], QPointF(rows[r].x(0), rows[r].x(1)));
    EXPECT_EQ(pd[i], QPointF(rows[r].pd(0), rows[r].pd(1)));
  }
  // Between kept points no row's X strays a spacing from the last kept one.
  int kept = 0;
  for (const Snapshot& s : rows) {
    while (kept + 1 < times.size() && times[kept + 1] <= s.t) ++kept;
    EXPECT_LT(std::hypot(s.x(0) - path[kept].x(), s.x(1) - path[kept].y()), xy->spacing());
  }

  // The paper's wall: the face is the line X = 0.2 m.
  QLineF face = xy->wallFace();
  ASSERT_FALSE(face.isNull());
  EXPECT_NEAR(face.p1().x(), 0.2, kTol);
  EXPECT_NEAR(face.p2().x(), 0.2, kTol);
  EXPECT_GT(std::abs(face.p2().y() - face.p1().y()), 0.05);
  // Turned and moved: both ends on the line n·(p − p_w) = 0.
  Scenario sc = w->runner().scenario();
  sc.wall.x = 0.21;
  sc.wall.y = 0.01;
  sc.wall.normal_deg = 150;
  ASSERT_TRUE(w->apply(sc));
  settle(*w);
  face = xy->wallFace();
  ASSERT_FALSE(face.isNull());
  const double nx = std::cos(150 * M_PI / 180), ny = std::sin(150 * M_PI / 180);
  for (QPointF p : {face.p1(), face.p2()})
    EXPECT_NEAR(nx * (p.x() - 0.21) + ny * (p.y() - 0.01), 0.0, 1e-12);
  EXPECT_GT(face.length(), 0.05);

  // Reach: l1 + l2 (and |l1 − l2| for unequal links).
  EXPECT_EQ(xy->reachRadii(), QList<double>{0.32});
  sc.arm.l2 = 0.12;
  ASSERT_TRUE(w->loadScenario(sc));
  ASSERT_EQ(xy->reachRadii().size(), 2);
  EXPECT_NEAR(xy->reachRadii()[0], 0.16 + 0.12, kTol);
  EXPECT_NEAR(xy->reachRadii()[1], 0.16 - 0.12, kTol);
  EXPECT_TRUE(xy->path(XyPathPlot::Track::kX).isEmpty());  // a new experiment starts over

  // Equal scales whatever the widget's shape: a metre across is a metre up.
  for (QSize size : {QSize(900, 400), QSize(400, 900)}) {
    xy->setWholeWorkspace(true);
    xy->resize(size);
    const ViewTransform v = xy->transform();
    const QPointF o = v.toScreen({0, 0}), ex = v.toScreen({1, 0}), ey = v.toScreen({0, 1});
    EXPECT_DOUBLE_EQ(ex.x() - o.x(), o.y() - ey.y());
    EXPECT_DOUBLE_EQ(ex.y(), o.y());
    EXPECT_DOUBLE_EQ(ey.x(), o.x());
    // And the whole outer circle is inside the plot area.
    for (QPointF p : {QPointF(-0.28, 0), QPointF(0.28, 0), QPointF(0, -0.28), QPointF(0, 0.28)}) {
      const QPointF s = v.toScreen(p);
      EXPECT_GE(s.x(), 0);
      EXPECT_LE(s.x(), v.size.width());
      EXPECT_GE(s.y(), 0);
      EXPECT_LE(s.y(), v.size.height());
    }
  }
}

TEST(XyPath, LegendWrapsInsteadOfRunningOffANarrowPane) {
  auto w = test::makeWindow(/*paused=*/true);
  w->showXyPath();
  XyPathPlot* xy = w->xyPath();
  const QFontMetricsF fm(xy->labelFont());
  for (int width : {1200, 560, 330}) {
    SCOPED_TRACE(width);
    const QRectF target(0, 0, width, 700);
    const std::vector<XyPathPlot::LegendEntry> legend = xy->legend(target);
    ASSERT_EQ(legend.size(), 5u);
    double last_row = 0;
    for (const XyPathPlot::LegendEntry& e : legend) {
      // Each label ends inside the pane (its line sample and gap are 27 px before the text).
      EXPECT_LE(e.at.x() + 27 + fm.horizontalAdvance(e.name), width) << e.name.toStdString();
      last_row = std::max(last_row, e.at.y());
    }
    if (width == 1200) {
      EXPECT_EQ(last_row, legend.front().at.y());  // wide: one row
    } else {
      EXPECT_GT(last_row, legend.front().at.y());  // narrow: wrapped
    }
    // The plot area starts below the last row, so no label is drawn over the plot.
    xy->resize(width, 700);
    const ViewTransform v = xy->transform();
    EXPECT_GT(v.size.height(), 0);
    EXPECT_LT(v.size.height(), 700 - last_row - fm.height() / 2);
  }
}

TEST(XyPath, IsInTheFigureExport) {
  QTemporaryDir dir;
  auto w = test::makeWindow(/*paused=*/true);
  steps(*w, 5000);
  ExportRequest req{dir.path(), "run", 800, true, false, true, false};
  const QStringList files = w->exportRun(req);
  EXPECT_TRUE(files.contains(dir.filePath("run-xy.png")));
  EXPECT_TRUE(files.contains(dir.filePath("run-plots.png")));
  QImage all(dir.filePath("run-plots.png"));
  EXPECT_EQ(all.size(), QSize(800, 480));
}

}  // namespace
}  // namespace implab::ui
