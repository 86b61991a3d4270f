// The timeline as a user drives it, offscreen: an experiment with slider moves, a wall drag, a
// Ctrl+drag perturbation, "critical", a pause and single steps; its export's JSON record replayed
// by the CLI gives the export's CSV byte for byte. Scrubbing shows a past step; branching there
// with Kt = 45 gives the CSV of a headless run with {"t": 6, "set": {"impedance.kt": 45}}.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <QApplication>
#include <QDoubleSpinBox>
#include <QFile>
#include <QPushButton>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "arm_view.h"
#include "energy_plot.h"
#include "implab/run.h"
#include "implab/run_log.h"
#include "implab/scenario_io.h"
#include "labeled_slider.h"
#include "main_window.h"
#include "parameter_panel.h"
#include "plot_panel.h"
#include "timeline_bar.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

using test::readAll;
using test::runCli;
using test::settle;
using test::steps;

std::unique_ptr<MainWindow> makePausedWindow() { return test::makeWindow(/*paused=*/true); }

TEST(Timeline, GuiExperimentReplaysByteForByteFromItsRecord) {
  auto w = makePausedWindow();
  steps(*w, 20000);  // 2 s
  LabeledSlider* kt = w->parameters()->kt();
  kt->slider()->setValue(kt->slider()->value() + 80);  // a slider move, as a drag does
  steps(*w, 1234);
  kt->slider()->setValue(kt->slider()->value() - 30);
  steps(*w, 20000);
  // Drag the wall 30 px to the left (towards the arm).
  ArmView* view = w->armView();
  const QPoint face = view->wallFaceOnScreen().toPoint() + QPoint(0, 40);
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, face);
  QTest::mouseMove(view, face + QPoint(-15, 0));
  QTest::mouseMove(view, face + QPoint(-30, 0));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, face + QPoint(-30, 0));
  steps(*w, 15000);
  // Ctrl+drag: pull the end effector with the spring for a while, then let go.
  const QPoint ee = view->rect().center();
  QTest::mousePress(view, Qt::LeftButton, Qt::ControlModifier, ee);
  QTest::mouseMove(view, ee + QPoint(20, 25));
  settle(*w);
  steps(*w, 3000);
  QTest::mouseMove(view, ee + QPoint(35, 10));
  steps(*w, 2000);
  QTest::mouseRelease(view, Qt::LeftButton, Qt::ControlModifier, ee + QPoint(35, 10));
  steps(*w, 4000);
  for (QPushButton* b : w->parameters()->findChildren<QPushButton*>())
    if (b->text() == "critical") b->click();
  settle(*w);
  // Paused: single steps with the Right key, and one frame with Shift+Right.
  for (int i = 0; i < 7; ++i) QTest::keyClick(w.get(), Qt::Key_Right);
  QTest::keyClick(w.get(), Qt::Key_Right, Qt::ShiftModifier);
  settle(*w);
  steps(*w, 3000);

  const Timeline tl = w->runner().timeline();
  EXPECT_GE(tl.events.size(), 6u);  // kt twice, the wall, perturbation on/moves/off, critical
  int wall_moves = 0, pulls = 0, releases = 0;
  for (const Event& e : tl.events) {
    if (e.kind == Event::Kind::kPerturbation) (e.on ? pulls : releases) += 1;
    for (const auto& kv : e.set) wall_moves += kv.first == "wall.x";
  }
  EXPECT_GE(wall_moves, 1);
  EXPECT_GE(pulls, 2);
  EXPECT_EQ(releases, 1);
  QTemporaryDir dir;
  ExportRequest req{dir.path(), "exp", 800, false, false, false, true};
  w->exportRun(req);
  const QByteArray gui = readAll(dir.path() + "/exp.csv");
  ASSERT_GT(gui.count('\n'), 6000);
  const auto rec = nlohmann::json::parse(readAll(dir.path() + "/exp.json").toStdString());
  EXPECT_EQ(rec["scenario"]["impedance"]["kt"], 90.0);  // the scenario at t = 0
  EXPECT_EQ(rec["events"].size(), tl.events.size());

  const QString again = dir.path() + "/again.csv";
  ASSERT_EQ(runCli("run -q --scenario " + (dir.path() + "/exp.json").toStdString() + " --csv " +
                   again.toStdString()),
            0);
  const QByteArray cli = readAll(again);
  EXPECT_EQ(gui.size(), cli.size());
  EXPECT_TRUE(gui == cli);
  // And the records' figures: the export's metrics and step count are the CLI's for the same
  // experiment (both from the replay at every step, with the Kt, Ke and wall in force).
  const auto cli_rec = nlohmann::json::parse(readAll(dir.path() + "/again.json").toStdString());
  for (const char* key : {"status", "steps", "t_end_s", "metrics"})
    EXPECT_EQ(rec["run"][key], cli_rec["run"][key]) << key;
}

TEST(Timeline, ScrubbingShowsThePastAndStepsBackAndForth) {
  auto w = makePausedWindow();
  steps(*w, 30000);
  const Snapshot at3 = w->runner().latest();
  steps(*w, 30000);
  emit w->timelineBar()->scrubbed(30000);  // as a drag on the bar does
  settle(*w);
  EXPECT_TRUE(w->runner().status().scrubbed());
  EXPECT_TRUE(w->runner().status().paused);
  EXPECT_EQ(w->runner().latest().t, at3.t);
  EXPECT_EQ(w->runner().latest().x, at3.x);
  // Both time plots read out the values at the cursor under their window bar.
  EXPECT_TRUE(w->plots()->cursorText().startsWith("at t = 3.0000 s:  X = "))
      << w->plots()->cursorText().toStdString();
  EXPECT_TRUE(w->energyPlot()->cursorText().startsWith("at t = 3.0000 s:  ΔE = "))
      << w->energyPlot()->cursorText().toStdString();
  QTest::keyClick(w.get(), Qt::Key_Left);
  settle(*w);
  EXPECT_EQ(w->runner().status().position_k, 29999);
  QTest::keyClick(w.get(), Qt::Key_Right, Qt::ShiftModifier);  // one frame: 20 ms
  settle(*w);
  EXPECT_EQ(w->runner().status().position_k, 30199);
  QTest::keyClick(w.get(), Qt::Key_End);
  settle(*w);
  EXPECT_EQ(w->runner().status().position_k, 60000);
  QTest::keyClick(w.get(), Qt::Key_Home);
  settle(*w);
  EXPECT_EQ(w->runner().status().position_k, 0);
  EXPECT_EQ(w->recorded().size(), 6001u);  // scrubbing adds no rows
  QTest::keyClick(w.get(), Qt::Key_End);   // back at the live end: no cursor
  settle(*w);
  EXPECT_TRUE(w->plots()->cursorText().isEmpty());
}

TEST(Timeline, BranchAtSixSecondsWithKt45EqualsTheHeadlessRunWithThatEvent) {
  auto w = makePausedWindow();
  steps(*w, 70000);
  emit w->timelineBar()->scrubbed(60000);
  settle(*w);
  w->parameters()->kt()->field()->setValue(45.0);  // typed into the field: a branch
  settle(*w);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(0), 45.0);
  EXPECT_TRUE(w->plots()->hasPreviousBranch());  // the abandoned 6..7 s, dashed
  steps(*w, 10000);
  QTemporaryDir dir;
  w->exportRun(ExportRequest{dir.path(), "branch", 800, false, false, false, true});

  std::ofstream(dir.path().toStdString() + "/scripted.json")
      << R"({"sim": {"duration": 7}, "events": [{"t": 6, "set": {"impedance.kt": 45}}]})";
  ASSERT_EQ(runCli("run -q --scenario " + dir.path().toStdString() + "/scripted.json --csv " +
                   dir.path().toStdString() + "/headless.csv"),
            0);
  const QByteArray gui = readAll(dir.path() + "/branch.csv");
  const QByteArray headless = readAll(dir.path() + "/headless.csv");
  EXPECT_EQ(gui.count('\n'), 7002);
  EXPECT_TRUE(gui == headless);
  emit w->timelineBar()->clearBranchRequested();
  EXPECT_FALSE(w->plots()->hasPreviousBranch());
}

// "Clear previous branch" shows while there is a previous branch: after a branch, and no longer
// after a reset, which clears the dashed branch (the button used to stay, with nothing to clear).
TEST(Timeline, TheClearBranchButtonGoesWithTheBranch) {
  auto w = makePausedWindow();
  steps(*w, 20000);
  emit w->timelineBar()->scrubbed(10000);
  settle(*w);
  w->parameters()->kt()->field()->setValue(45.0);  // a branch at 1 s
  settle(*w);
  QToolButton* clear = nullptr;
  for (QToolButton* b : w->timelineBar()->findChildren<QToolButton*>())
    if (b->text() == "Clear previous branch") clear = b;
  ASSERT_NE(clear, nullptr);
  ASSERT_TRUE(w->plots()->hasPreviousBranch());
  EXPECT_FALSE(clear->isHidden());
  QTest::keyClick(w.get(), Qt::Key_Backspace);  // reset to t = 0
  settle(*w);
  steps(*w, 100);
  EXPECT_FALSE(w->plots()->hasPreviousBranch());
  EXPECT_TRUE(clear->isHidden());
}

// A scenario file's events, opened in the desktop program, run when the run reaches them and are
// recorded like live changes.
TEST(Timeline, OpenedFileEventsRunWhenReached) {
  auto w = makePausedWindow();
  const Scenario sc = builtinScenario("paper");
  auto events =
      eventsFromJson(nlohmann::json::parse(R"([{"t": 0.5, "set": {"impedance.kt": 45}}])"), sc);
  ASSERT_TRUE(w->loadScenario(sc, nullptr, events));
  steps(*w, 4999);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(0), 90.0);
  steps(*w, 2);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(0), 45.0);
  const Timeline tl = w->runner().timeline();
  ASSERT_EQ(tl.events.size(), 1u);
  EXPECT_EQ(tl.events[0].step, 5000);
}

}  // namespace
}  // namespace implab::ui
