// Undo and redo of the user's scenario changes: a slider drag is one command; undo restores the
// exact previous scenario (every field, per-axis values and values no control shows) and redo the
// exact new one; a wall drag is undoable; undoing during a run is a live change recorded in the
// timeline; a refused change records nothing; the history list and Edit menu show the texts.
#include <gtest/gtest.h>

#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMouseEvent>
#include <QSlider>
#include <QTest>
#include <QTimer>
#include <QUndoStack>
#include <QUndoView>
#include <nlohmann/json.hpp>

#include "arm_view.h"
#include "implab/event.h"
#include "implab/scenario_io.h"
#include "labeled_slider.h"
#include "main_window.h"
#include "parameter_panel.h"
#include "scenario_command.h"
#include "scenario_history.h"
#include "undo_history_dock.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

using test::makeWindow;
using test::settle;
using test::waitUntil;

// Every key of the parameter table, the name and the description, bit for bit (the JSON text
// writes each double in its shortest form that reads back to the same bits).
void expectSameScenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(scenarioToText(a), scenarioToText(b));
  EXPECT_TRUE(diffEvent(a, b).set.empty());
}

// The paper with values the panel cannot show: Kt per axis (it shows X) and Be below the log
// slider's minimum of 0.001 N·s/m.
Scenario unusualScenario() {
  Scenario sc = builtinScenario("paper");
  sc.impedance.kt = Eigen::Vector2d(90.0, 61.25);
  sc.wall.be = 1.2345678901234567e-4;
  return sc;
}

QUndoStack& stackOf(MainWindow& w) { return *w.history()->stack(); }

TEST(Undo, SliderDragIsOneCommandAndUndoRedoRestoreTheExactScenarios) {
  auto w = makeWindow(true);
  ASSERT_TRUE(w->loadScenario(unusualScenario()));
  settle(*w);
  const Scenario a = w->runner().appliedScenario();
  ASSERT_EQ(a.impedance.kt, Eigen::Vector2d(90.0, 61.25));

  // A drag, as QSlider's own mouse handling does it: down, positions (each emits valueChanged,
  // each applied live), up.
  QSlider* s = w->parameters()->kt()->slider();
  const int p0 = s->value();
  s->setSliderDown(true);
  for (int dp : {-10, -25, -40, -60}) s->setSliderPosition(p0 + dp);
  s->setSliderDown(false);
  settle(*w);
  const double shown = w->parameters()->kt()->value();
  const Scenario b = w->runner().appliedScenario();
  EXPECT_EQ(b.impedance.kt, Eigen::Vector2d(shown, shown));
  EXPECT_EQ(b.wall.be, a.wall.be);
  ASSERT_EQ(stackOf(*w).count(), 1);
  EXPECT_EQ(stackOf(*w).text(0), QStringLiteral("Kt [90, 61.25] → %1 N/m").arg(shown));

  stackOf(*w).undo();
  settle(*w);
  expectSameScenario(w->runner().appliedScenario(), a);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt, Eigen::Vector2d(90.0, 61.25));
  EXPECT_EQ(w->runner().appliedScenario().wall.be, 1.2345678901234567e-4);
  EXPECT_EQ(w->parameters()->kt()->value(), 90.0);  // the panel follows

  stackOf(*w).redo();
  settle(*w);
  expectSameScenario(w->runner().appliedScenario(), b);

  // A drag that ends where it began leaves no command.
  s->setSliderDown(true);
  s->setSliderPosition(s->value() + 30);
  s->setSliderPosition(p0 - 60);
  s->setSliderDown(false);
  settle(*w);
  EXPECT_EQ(stackOf(*w).count(), 1);
  expectSameScenario(w->runner().appliedScenario(), b);
}

// Holding the mouse on the groove repeats page steps, each applied live: one command too.
TEST(Undo, HoldingTheMouseOnASliderGrooveIsOneCommand) {
  auto w = makeWindow(true);
  QSlider* s = w->parameters()->kt()->slider();
  const int p0 = s->value();
  const QPoint end(s->width() - 2, s->height() / 2);  // far right of the handle
  QTest::mousePress(s, Qt::LeftButton, Qt::NoModifier, end);
  ASSERT_TRUE(waitUntil([&] { return s->value() >= p0 + 3 * s->pageStep(); }));
  QTest::mouseRelease(s, Qt::LeftButton, Qt::NoModifier, end);
  settle(*w);
  EXPECT_EQ(stackOf(*w).count(), 1);
  stackOf(*w).undo();
  settle(*w);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt, Eigen::Vector2d(90.0, 90.0));
}

TEST(Undo, WallDragInTheArmViewIsOneUndoableCommand) {
  auto w = makeWindow(true);
  ArmView* view = w->armView();
  const Scenario a = w->runner().appliedScenario();
  const QPoint start = view->wallFaceOnScreen().toPoint() + QPoint(0, 40);  // on the face
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, start);
  for (int dx : {-10, -20, -30, -40}) QTest::mouseMove(view, start + QPoint(dx, 0));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, start + QPoint(-40, 0));
  settle(*w);
  const Scenario b = w->runner().appliedScenario();
  ASSERT_NE(b.wall.x, a.wall.x);
  ASSERT_EQ(stackOf(*w).count(), 1);
  EXPECT_EQ(stackOf(*w).text(0), QStringLiteral("Move wall to x = %1 m").arg(b.wall.x, 0, 'g', 6));

  stackOf(*w).undo();
  settle(*w);
  expectSameScenario(w->runner().appliedScenario(), a);
  stackOf(*w).redo();
  settle(*w);
  expectSameScenario(w->runner().appliedScenario(), b);
}

TEST(Undo, UndoDuringARunIsALiveChangeInTheTimeline) {
  auto w = makeWindow(false);  // running
  ASSERT_TRUE(waitUntil([&] { return w->runner().status().t > 0.05; }));
  w->parameters()->kt()->field()->setValue(45.0);  // typed: one command
  ASSERT_TRUE(waitUntil([&] { return w->runner().timeline().events.size() == 1; }));
  ASSERT_EQ(stackOf(*w).text(0), "Kt 90 → 45 N/m");
  const long k_change = w->runner().timeline().events.back().step;
  ASSERT_TRUE(waitUntil([&] { return w->runner().status().position_k > k_change + 100; }));

  stackOf(*w).undo();
  ASSERT_TRUE(waitUntil([&] { return w->runner().timeline().events.size() == 2; }));
  const Event undo = w->runner().timeline().events.back();
  EXPECT_EQ(undo.kind, Event::Kind::kSet);
  ASSERT_EQ(undo.set.size(), 1u);
  EXPECT_EQ(undo.set[0].first, "impedance.kt");
  EXPECT_EQ(undo.set[0].second, nlohmann::json(90.0));  // the old value
  EXPECT_GT(undo.step, k_change);                       // later, while running
  settle(*w);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt, Eigen::Vector2d(90.0, 90.0));
  EXPECT_FALSE(w->runner().status().paused);
}

// A branch discards the future, and with it the changes made there: undo after a branch reaches
// the branch's own change and what came before the branch point, never a change of the abandoned
// future, and redo cannot bring one back.
TEST(Undo, AfterABranchUndoAndRedoStayInTheBranch) {
  auto w = makeWindow(/*paused=*/true);
  auto stepTo = [&](long k) {
    w->runner().stepBy(k - w->runner().status().position_k);
    ASSERT_TRUE(waitUntil([&] { return w->runner().status().position_k == k; }));
    settle(*w);
  };
  stepTo(2000);
  Scenario dt20 = w->runner().scenario();
  dt20.impedance.dt.setConstant(20.0);
  ASSERT_TRUE(w->apply(dt20));  // at 0.2 s: before the branch point
  settle(*w);
  stepTo(6000);
  w->parameters()->kt()->field()->setValue(45.0);  // at 0.6 s: the future the branch discards
  settle(*w);
  stepTo(8000);
  emit w->timelineBar()->scrubbed(4000);  // back to 0.4 s
  settle(*w);
  ASSERT_EQ(w->runner().appliedScenario().impedance.kt(0), 90.0);
  w->parameters()->kt()->field()->setValue(200.0);  // a branch at 0.4 s
  ASSERT_TRUE(waitUntil([&] { return w->history()->stack()->count() == 2; }));
  settle(*w);
  QUndoStack& stack = stackOf(*w);
  ASSERT_EQ(stack.count(), 2);  // Dt 2 → 20, Kt 90 → 200; not Kt 90 → 45
  EXPECT_EQ(stack.text(0), "Dt 2 → 20 N·s/m");
  EXPECT_EQ(stack.text(1), "Kt 90 → 200 N/m");
  stack.undo();
  settle(*w);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(0), 90.0);
  EXPECT_EQ(stack.undoText(), "Dt 2 → 20 N·s/m");
  stack.undo();
  settle(*w);
  EXPECT_EQ(w->runner().appliedScenario().impedance.dt(0), 2.0);
  EXPECT_FALSE(stack.canUndo());
  stack.redo();
  stack.redo();
  settle(*w);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(0), 200.0);  // never 45
  EXPECT_FALSE(stack.canRedo());
}

// A branch in the middle of a wall drag keeps the drag up to the branch point: its command then
// ends at the wall the branch began from, and undo and redo never reach the abandoned future's
// end. Before, the history listed "Move wall to x = 0.1476 m" (the drag's end, after the branch
// point), and its redo moved the wall there: a value this branch never had.
TEST(Undo, ABranchInsideADragKeepsTheDragUpToTheBranch) {
  std::vector<Scenario> applied;
  ScenarioHistory history([&](const Scenario& sc) { return applied.push_back(sc), true; }, nullptr);
  QWidget view;
  history.watchDrags(&view);
  auto mouse = [&](QEvent::Type type) {
    QMouseEvent e(type, QPointF(5, 5), QPointF(5, 5), Qt::LeftButton,
                  type == QEvent::MouseButtonPress ? Qt::LeftButton : Qt::NoButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&view, &e);
  };
  auto withWall = [](double x) {
    Scenario sc = builtinScenario("paper");
    sc.wall.x = x;
    return sc;
  };
  // The drag: the wall 0.2 → 0.19 → 0.18 → 0.17 m at steps 1000, 2000 and 3000, one command.
  mouse(QEvent::MouseButtonPress);
  history.record(withWall(0.2), withWall(0.19), "Move wall", 1000);
  history.record(withWall(0.19), withWall(0.18), "Move wall", 2000);
  history.record(withWall(0.18), withWall(0.17), "Move wall", 3000);
  mouse(QEvent::MouseButtonRelease);
  ASSERT_EQ(history.stack()->count(), 1);
  // Scrubbed back to step 2500 (the wall at 0.18 m), Kt 90 → 30: a branch at 2500.
  Scenario kt30 = withWall(0.18);
  kt30.impedance.kt.setConstant(30.0);
  history.record(withWall(0.18), kt30, {}, 2500);
  history.dropAfter(2500, kt30);
  QUndoStack& stack = *history.stack();
  ASSERT_EQ(stack.count(), 2);
  EXPECT_EQ(stack.text(0).toStdString(),
            describeChange(withWall(0.2), withWall(0.18), "Move wall").toStdString());
  stack.undo();
  stack.undo();
  ASSERT_EQ(applied.size(), 2u);
  expectSameScenario(applied[1], withWall(0.2));
  stack.redo();
  ASSERT_EQ(applied.size(), 3u);
  expectSameScenario(applied[2], withWall(0.18));  // never 0.17
  // A branch at the drag's first step leaves nothing of it.
  history.dropAfter(999, withWall(0.2));
  EXPECT_EQ(stack.count(), 0);
}

// A refusal's message shows under the parameters, then goes by itself after kErrorSeconds (it
// used to stay through pauses and scrubs, holding the stability verdict out of view).
TEST(Undo, ARefusalsMessageGoesByItself) {
  auto w = makeWindow(/*paused=*/true);
  Scenario unstable = w->runner().scenario();
  unstable.control.kv = 0.0;  // the sampled inner loop is unstable: refused by validate
  EXPECT_FALSE(w->apply(unstable));
  QLabel* shown = nullptr;
  for (QLabel* l : w->parameters()->findChildren<QLabel*>())
    if (l->text().contains("control.kv must lie between")) shown = l;
  ASSERT_NE(shown, nullptr);
  EXPECT_FALSE(shown->isHidden());
  QTimer* timer = nullptr;
  for (QTimer* t : w->parameters()->findChildren<QTimer*>())
    if (t->isActive() && t->interval() == int(ParameterPanel::kErrorSeconds * 1000)) timer = t;
  ASSERT_NE(timer, nullptr) << "no timer will clear the message";
  timer->start(1);  // its time, now
  ASSERT_TRUE(waitUntil([&] { return shown->isHidden(); }));
}

TEST(Undo, ARefusedChangeRecordsNothing) {
  auto w = makeWindow(true);
  w->parameters()->kt()->field()->setValue(45.0);
  settle(*w);
  ASSERT_EQ(stackOf(*w).count(), 1);
  const Scenario before = w->runner().scenario();
  Scenario bad = before;
  bad.impedance.mt = Eigen::Vector2d(-1.0, 2.0);  // below impedance.mt's minimum
  EXPECT_FALSE(w->apply(bad));
  settle(*w);
  EXPECT_EQ(stackOf(*w).count(), 1);
  EXPECT_EQ(stackOf(*w).index(), 1);
  expectSameScenario(w->runner().scenario(), before);
  Scenario same = before;  // nothing differs: nothing to undo
  EXPECT_TRUE(w->apply(same));
  EXPECT_EQ(stackOf(*w).count(), 1);
}

TEST(Undo, HistoryListAndEditMenuShowTheTextsAndALoadClearsThem) {
  auto w = makeWindow(true);
  w->parameters()->kt()->field()->setValue(45.0);
  w->parameters()->wallToggle()->click();
  settle(*w);
  QAbstractItemModel* rows = w->historyDock()->view()->model();
  ASSERT_EQ(rows->rowCount(), 3);
  EXPECT_EQ(rows->index(0, 0).data().toString(), "Scenario as loaded");
  EXPECT_EQ(rows->index(1, 0).data().toString(), "Kt 90 → 45 N/m");
  EXPECT_EQ(rows->index(2, 0).data().toString(), "Wall off");

  QAction* undo = nullptr;
  for (QAction* a : w->menuBar()->actions())
    if (a->text() == "&Edit") undo = a->menu()->actions().value(0);
  ASSERT_NE(undo, nullptr);
  EXPECT_EQ(undo->text(), "Undo Wall off");
  undo->trigger();
  settle(*w);
  EXPECT_TRUE(w->runner().appliedScenario().wall.enabled);

  // Ctrl+Z in the focused Kt field undoes the scenario change, not the field's text.
  w->activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(w.get()));
  QLineEdit* field = w->parameters()->kt()->field()->findChild<QLineEdit*>();
  field->setFocus();
  QTest::keyClick(field, Qt::Key_Z, Qt::ControlModifier);
  settle(*w);
  EXPECT_EQ(stackOf(*w).index(), 0);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(0), 90.0);
  QTest::keyClick(field, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  settle(*w);
  EXPECT_EQ(stackOf(*w).index(), 1);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(0), 45.0);

  ASSERT_TRUE(w->loadScenario(builtinScenario("paper")));  // a new experiment from t = 0
  EXPECT_EQ(stackOf(*w).count(), 0);
}

// The texts, written out by hand for each kind of change.
TEST(Undo, DescribesEachKindOfChange) {
  const Scenario a = builtinScenario("paper");
  Scenario b = a;
  EXPECT_EQ(describeChange(a, b), "");
  b.name = "renamed";  // not a parameter
  EXPECT_EQ(describeChange(a, b), "");
  b = a;
  b.wall.x = 0.25;
  b.wall.y = 0.1;
  EXPECT_EQ(describeChange(a, b), "Move wall to (x, y) = (0.25, 0.1) m");
  b = a;
  b.wall.normal_deg = 150.0;
  EXPECT_EQ(describeChange(a, b), "Wall normal 180 → 150 deg");
  b = a;
  b.wall.enabled = false;
  EXPECT_EQ(describeChange(a, b), "Wall off");
  b = a;
  b.sim.plant = PlantKind::kBox2D;
  b.wall.rigid = true;
  EXPECT_EQ(describeChange(a, b), "Plant analytic → box2d (rigid wall)");
  b = a;
  b.impedance.dt = Eigen::Vector2d(20.0, 20.0);
  b.control.kp = 2500.0;
  EXPECT_EQ(describeChange(a, b), "Kp 4000 → 2500 1/s², Dt 2 → 20 N·s/m");
  EXPECT_EQ(describeChange(b, a, "Paper values"),
            "Paper values: Kp 2500 → 4000 1/s², Dt 20 → 2 N·s/m");
  b.impedance.kt = Eigen::Vector2d(45.0, 45.0);
  b.wall.ke = 5000.0;
  EXPECT_EQ(describeChange(b, a, "Paper values"), "Paper values: 4 parameters");
  EXPECT_EQ(describeChange(a, b), "4 parameters (Kp, Dt, Kt, Ke)");
}

}  // namespace
}  // namespace implab::ui
