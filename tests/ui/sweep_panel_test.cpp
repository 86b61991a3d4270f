// The sweep panel as a user drives it: a small map fills in with the same numbers as the
// single-run path, its CSV export is the CLI's sweep output byte for byte, a click loads the
// cell's point into the live run, Cancel stops a long sweep, the figure exports decode.
#include "sweep_panel.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QMouseEvent>
#include <QRegularExpression>
#include <QSpinBox>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <QThread>
#include <functional>

#include "implab/scenario_io.h"
#include "main_window.h"
#include "sweep_map_view.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

using test::readAll;
using test::runCli;
using test::waitUntil;

constexpr int kSweepWaitMs = 60000;  // a sweep may take a while under the sanitizers

void setAxis(const SweepPanel::AxisControls& a, const QString& key, const QString& from,
             const QString& to, bool log, int count) {
  a.key->setCurrentIndex(a.key->findText(key));
  a.start->setText(from);
  a.stop->setText(to);
  a.scale->setCurrentIndex(log ? 1 : 0);
  a.count->setValue(count);
}

// A 3 × 2 map of short runs: Kt (X, log) × Ke (Y, linear).
void smallSweep(SweepPanel& p) {
  setAxis(p.xControls(), "impedance.kt", "30", "300", true, 3);
  setAxis(p.yControls(), "wall.ke", "1000", "5000", false, 2);
  p.duration()->setValue(0.3);
}

// Starts the panel's sweep and waits until every row has arrived.
testing::AssertionResult runToEnd(SweepPanel& p) {
  if (!p.startSweep()) return testing::AssertionFailure() << "the sweep did not start";
  if (!waitUntil([&] { return !p.running(); }, kSweepWaitMs))
    return testing::AssertionFailure() << "timed out";
  p.poll();
  return testing::AssertionSuccess();
}

TEST(SweepPanel, MapFillsWithTheSingleRunPathsNumbers) {
  SweepPanel p;
  Scenario live = builtinScenario("paper");
  live.trajectory.x0 = 0.199;  // starts 1 mm from the wall, so 0.3 s runs touch it
  p.setLiveScenario(live);
  smallSweep(p);
  ASSERT_TRUE(runToEnd(p));
  ASSERT_EQ(p.rows().size(), 6u);
  EXPECT_EQ(p.map()->cellsDone(), 6);
  const double kts[] = {30, std::sqrt(30.0 * 300.0), 300}, kes[] = {1000, 5000};
  for (int iy = 0; iy < 2; ++iy) {
    for (int ix = 0; ix < 3; ++ix) {
      const auto& row = p.rows()[size_t(iy * 3 + ix)];
      ASSERT_TRUE(row.has_value());
      // The second path: the scenario built by hand and run alone.
      Scenario sc = live;
      sc.sim.duration = 0.3;
      sc.impedance.kt = Eigen::Vector2d::Constant(kts[ix]);
      sc.wall.ke = kes[iy];
      const RunMetrics alone = runMetrics(sc);
      EXPECT_NEAR(row->metrics.peak_force_n, alone.peak_force_n, 1e-9 * (1 + alone.peak_force_n));
      EXPECT_EQ(row->metrics.status, RunStatus::kOk);
      ASSERT_TRUE(row->metrics.first_contact_s.has_value());
    }
  }
}

TEST(SweepPanel, CsvExportIsTheClisSweepByteForByte) {
  SweepPanel p;
  p.setLiveScenario(builtinScenario("paper"));
  smallSweep(p);
  ASSERT_TRUE(runToEnd(p));
  QTemporaryDir dir;
  const QString gui = dir.filePath("gui.csv"), cli = dir.filePath("cli.csv");
  p.exportCsv(gui);
  // The map's Y axis is the first grid (slowest), X the last (fastest).
  const std::string args =
      "sweep -q --scenario paper --duration 0.3 --grid wall.ke=1000:5000:2"
      " --grid impedance.kt=log:30:300:3 --out " +
      cli.toStdString();
  ASSERT_EQ(runCli(args), 0) << args;
  const std::string a = readAll(gui).toStdString(), b = readAll(cli).toStdString();
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(SweepPanel, ClickingACellLoadsItsPointIntoTheLiveRun) {
  MainWindow::Options o;
  o.scenario = builtinScenario("paper");
  o.use_settings = false;
  o.start_paused = true;
  MainWindow w(o);
  w.resize(1600, 1000);
  w.show();
  SweepPanel& p = *w.sweep();
  smallSweep(p);
  ASSERT_TRUE(runToEnd(p));
  // The cell's centre on screen, from the map's own geometry: X index 2, Y index 1.
  SweepMapView* map = p.map();
  map->resize(600, 500);
  std::optional<QPoint> target;
  for (int y = 0; y < map->height() && !target; y += 2)
    for (int x = 0; x < map->width() && !target; x += 2)
      if (map->cellAt(QPointF(x, y)) == QPoint(2, 1)) target = QPoint(x + 6, y + 6);
  ASSERT_TRUE(target.has_value());
  QMouseEvent press(QEvent::MouseButtonPress, QPointF(*target), map->mapToGlobal(QPointF(*target)),
                    Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(map, &press);
  w.runner().sync();
  const Scenario applied = w.runner().appliedScenario();
  EXPECT_DOUBLE_EQ(applied.impedance.kt(0), 300.0);
  EXPECT_DOUBLE_EQ(applied.impedance.kt(1), 300.0);
  EXPECT_DOUBLE_EQ(applied.wall.ke, 5000.0);
  EXPECT_DOUBLE_EQ(applied.impedance.dt(0), 2.0);  // the rest is the live run's
}

TEST(SweepPanel, CancelStopsALongSweepSoon) {
  SweepPanel p;
  p.setLiveScenario(builtinScenario("paper"));
  setAxis(p.xControls(), "impedance.kt", "10", "1000", true, 40);
  setAxis(p.yControls(), "wall.ke", "100", "100000", true, 40);
  p.duration()->setValue(15.0);
  ASSERT_TRUE(p.startSweep());
  ASSERT_TRUE(p.running());
  p.cancelSweep();
  // A liveness bound, not a speed figure: one chunk in flight per worker at most.
  ASSERT_TRUE(waitUntil([&] { return !p.running(); }, kSweepWaitMs));
  p.poll();
  long done = 0;
  for (const auto& r : p.rows()) done += r.has_value();
  EXPECT_LT(done, 1600);
}

// A 40 × 40 Kt × Ke sweep of the paper over `duration` s, started and polled until its first rows
// are in (or it ended).
void startKtKeSweep(SweepPanel& p, double duration) {
  p.setLiveScenario(builtinScenario("paper"));
  setAxis(p.xControls(), "impedance.kt", "10", "1000", true, 40);
  setAxis(p.yControls(), "wall.ke", "100", "100000", true, 40);
  p.duration()->setValue(duration);
  ASSERT_TRUE(p.startSweep());
  ASSERT_TRUE(waitUntil(
      [&] {
        p.poll();
        return p.runsDone() > 0 || !p.running();
      },
      kSweepWaitMs));
}

// The 40 × 40 Kt × Ke sweep, cancelled soon after its first run: *done of its 1600 runs finished.
void cancelledKtKeSweep(SweepPanel& p, long* done) {
  startKtKeSweep(p, 15.0);  // past the paper's contact at 5 s, so the runs differ and take time
  if (::testing::Test::HasFatalFailure()) return;
  p.cancelSweep();
  ASSERT_TRUE(waitUntil([&] { return !p.running(); }, kSweepWaitMs));
  p.poll();
  *done = p.runsDone();
  ASSERT_GT(*done, 0);
  ASSERT_LT(*done, 1600) << "the sweep ended before it was cancelled";
}

// An export of an incomplete sweep asks `question` first: declined, it writes nothing; accepted,
// it writes the file.
void expectAskedFirst(SweepPanel& p, const QString& path, const QString& question,
                      bool (SweepPanel::*exportTo)(const QString&)) {
  {
    test::AnswerMessageBoxes no(&p, QMessageBox::No);
    EXPECT_FALSE((p.*exportTo)(path));
    EXPECT_EQ(no.texts, QStringList{question});
  }
  EXPECT_FALSE(QFile::exists(path));
  {
    test::AnswerMessageBoxes yes(&p, QMessageBox::Yes);
    EXPECT_TRUE((p.*exportTo)(path));
    EXPECT_EQ(yes.texts, QStringList{question});
  }
}

TEST(SweepPanel, ACancelledSweepsCsvSaysHowManyRunsItHolds) {
  SweepPanel p;
  long done = 0;
  cancelledKtKeSweep(p, &done);
  if (HasFatalFailure()) return;
  EXPECT_EQ(p.runsTotal(), 1600);
  QTemporaryDir dir;
  const QString path = dir.filePath("part.csv");
  const QString question = QString(
                               "The sweep was cancelled after %1 of 1600 runs. Export the %1 "
                               "finished rows to 'part.csv'?")
                               .arg(done);
  expectAskedFirst(p, path, question, &SweepPanel::exportCsvInteractive);
  const QByteArray csv = readAll(path);
  EXPECT_EQ(csv.count('\n'), 1 + done);  // the header and the finished rows
  bool said = false;
  for (QLabel* l : p.findChildren<QLabel*>())
    said = said || l->text() == QString("exported %1 of 1600 runs to %2").arg(done).arg(path);
  EXPECT_TRUE(said) << "no status line names the numbers";
  // The rows are the ones exportCsv writes.
  EXPECT_EQ(p.exportCsv(dir.filePath("plain.csv")), done);
  EXPECT_EQ(readAll(dir.filePath("plain.csv")), csv);
}

// A cancelled sweep's map asks first too (PNG and SVG), with its numbers, and the status line says
// how many runs the figure holds; declined, nothing is written. Before, the figure was saved
// without a question and "saved FILE" replaced the status line's "cancelled after N of M runs".
TEST(SweepPanel, ACancelledSweepsMapAsksBeforeItIsExported) {
  SweepPanel p;
  long done = 0;
  cancelledKtKeSweep(p, &done);
  if (HasFatalFailure()) return;
  QTemporaryDir dir;
  for (const char* name : {"part.png", "part.svg"}) {
    const QString path = dir.filePath(name);
    const QString question = QString(
                                 "The sweep was cancelled after %1 of 1600 runs. Export the map "
                                 "of the %1 finished runs to '%2'?")
                                 .arg(done)
                                 .arg(name);
    expectAskedFirst(p, path, question, &SweepPanel::exportFigureInteractive);
    EXPECT_GT(QFileInfo(path).size(), 1000) << name;
    bool said = false;
    for (QLabel* l : p.findChildren<QLabel*>())
      said = said || l->text() == QString("exported %1 of 1600 runs to %2").arg(done).arg(path);
    EXPECT_TRUE(said) << "no status line names the numbers";
  }
}

TEST(SweepPanel, ARunningSweepsCsvHoldsTheRowsTheQuestionCounts) {
  SweepPanel p;
  startKtKeSweep(p, 15.0);
  if (HasFatalFailure()) return;
  ASSERT_TRUE(p.running()) << "the sweep ended before the export";
  QTemporaryDir dir;
  const QString path = dir.filePath("now.csv");
  QStringList texts;
  {
    test::AnswerMessageBoxes yes(&p, QMessageBox::Yes);
    EXPECT_TRUE(p.exportCsvInteractive(path));
    texts = yes.texts;
  }
  p.cancelSweep();
  ASSERT_EQ(texts.size(), 1);
  const QRegularExpressionMatch m =
      QRegularExpression(
          "^The sweep is still running: (\\d+) of 1600 runs are done\\. Export the "
          "\\1 finished rows to 'now\\.csv'\\?$")
          .match(texts.front());
  ASSERT_TRUE(m.hasMatch()) << texts.front().toStdString();
  const long asked = m.captured(1).toLong();
  EXPECT_GT(asked, 0);
  EXPECT_EQ(readAll(path).count('\n'), 1 + asked) << "the rows written are the rows counted";
}

TEST(SweepPanel, ACompleteSweepExportsWithoutAQuestion) {
  SweepPanel p;
  p.setLiveScenario(builtinScenario("paper"));
  smallSweep(p);
  ASSERT_TRUE(runToEnd(p));
  QTemporaryDir dir;
  test::AnswerMessageBoxes any(&p, QMessageBox::No);
  EXPECT_TRUE(p.exportCsvInteractive(dir.filePath("asked.csv")));
  EXPECT_TRUE(any.texts.isEmpty()) << any.texts.join(" | ").toStdString();
  EXPECT_EQ(p.exportCsv(dir.filePath("plain.csv")), 6);
  EXPECT_EQ(readAll(dir.filePath("asked.csv")), readAll(dir.filePath("plain.csv")));
}

// An axis offers every numeric key that a cell's click can load into the live run: not sim.step
// or sim.duration (a live change refuses them; the panel's own field is the runs' duration).
TEST(SweepPanel, AxesOfferTheKeysACellCanLoad) {
  SweepPanel p;
  for (const SweepPanel::AxisControls* a : {&p.xControls(), &p.yControls()}) {
    EXPECT_GE(a->key->findText("impedance.kt"), 0);
    EXPECT_GE(a->key->findText("wall.ke"), 0);
    EXPECT_GE(a->key->findText("trajectory.x0"), 0);
    EXPECT_LT(a->key->findText("sim.duration"), 0);
    EXPECT_LT(a->key->findText("sim.step"), 0);
  }
}

TEST(SweepPanel, BadRangeIsRefusedAndNothingRuns) {
  SweepPanel p;
  p.setLiveScenario(builtinScenario("paper"));
  setAxis(p.xControls(), "impedance.kt", "-5", "100", true, 4);  // log of a negative start
  EXPECT_FALSE(p.startSweep());
  EXPECT_FALSE(p.running());
  EXPECT_EQ(p.spec(), nullptr);
}

TEST(SweepPanel, FigureExportsDecode) {
  SweepPanel p;
  p.setLiveScenario(builtinScenario("paper"));
  smallSweep(p);
  ASSERT_TRUE(runToEnd(p));
  QTemporaryDir dir;
  p.exportFigure(dir.filePath("map.png"));
  p.exportFigure(dir.filePath("map.svg"));
  QImage img(dir.filePath("map.png"));
  EXPECT_EQ(img.size(), QSize(1100, 900));
  QSvgRenderer svg(dir.filePath("map.svg"));
  EXPECT_TRUE(svg.isValid());
}

TEST(SweepPlot, HeatmapAndLineAreDrawnAtTheirSize) {
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  ASSERT_EQ(
      runCli("sweep -q --duration 0.2 --grid impedance.kt=log:30:300:3 --grid wall.ke=1000:5000:2"
             " --out " +
             d + "/two.csv --plot " + d + "/two.png --map peak_force_n"),
      0);
  EXPECT_EQ(QImage(dir.filePath("two.png")).size(), QSize(1100, 900));
  ASSERT_EQ(runCli("sweep -q --duration 0.2 --grid impedance.kt=30:300:4 --out " + d +
                   "/one.csv --plot " + d + "/one.svg --map final_force_n"),
            0);
  EXPECT_TRUE(QSvgRenderer(dir.filePath("one.svg")).isValid());
}

// The title names the base as it was run: "paper" alone said nothing of a --set that changed it.
// The swept key is the map's axis, not the base's.
TEST(SweepPlot, TheTitleNamesWhatTheBaseChanged) {
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  ASSERT_EQ(runCli("sweep -q --duration 0.2 --set impedance.dt=30 --set impedance.kt=50"
                   " --grid impedance.kt=30:300:2 --out " +
                   d + "/t.csv --plot " + d + "/t.svg --map peak_force_n"),
            0);
  const QByteArray svg = readAll(dir.filePath("t.svg"));
  EXPECT_TRUE(svg.contains("paper, impedance.dt = 30")) << svg.left(400).toStdString();
  EXPECT_TRUE(svg.contains("sim.duration = 0.2"));
  EXPECT_FALSE(svg.contains("impedance.kt ="));  // swept
}

TEST(SweepPlot, MapsItCannotDrawAreRefusedBeforeAnythingRuns) {
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  const std::string three =
      " --grid impedance.kt=30:300:2 --grid wall.ke=1000:5000:2 --grid impedance.dt=1:5:2";
  EXPECT_EQ(runCli("sweep -q --duration 0.2" + three + " --out " + d + "/a.csv --plot " + d +
                   "/a.png --map peak_force_n 2>/dev/null"),
            2);
  EXPECT_EQ(runCli("sweep -q --duration 0.2 --grid impedance.kt=30:300:2 --random 5 --out " + d +
                   "/b.csv --plot " + d + "/b.png --map peak_force_n 2>/dev/null"),
            2);
  EXPECT_EQ(runCli("sweep -q --duration 0.2 --grid impedance.kt=30:300:2 --out " + d +
                   "/c.csv --plot " + d + "/c.png --map no_such_metric 2>/dev/null"),
            2);
  EXPECT_EQ(runCli("sweep -q --duration 0.2 --grid impedance.kt=30:300:2 --out " + d +
                   "/e.csv --plot " + d + "/e.jpg --map peak_force_n 2>/dev/null"),
            2);
  EXPECT_TRUE(QDir(dir.path()).entryList(QDir::Files).isEmpty()) << "nothing may be written";
}

}  // namespace
}  // namespace implab::ui
