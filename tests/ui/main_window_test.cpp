// The main window as a user drives it: it runs, the sliders and the mouse change the simulation,
// the wall toggle removes contact, exports are valid files, the stability panel shows the
// formulas' numbers, bad input changes nothing, divergence shows its banner.
#include "main_window.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QKeyEvent>
#include <QLineEdit>
#include <QLineF>
#include <QPushButton>
#include <QSlider>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <QTimer>
#include <cmath>
#include <functional>

#include "arm_view.h"
#include "implab/scenario_io.h"
#include "labeled_slider.h"
#include "parameter_panel.h"
#include "stability_panel.h"
#include "view_transform.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

using test::makeWindow;
using test::settle;
using test::waitUntil;

TEST(MainWindow, BuildsAndRunsOneSecond) {
  auto w = makeWindow();
  // Frames keep coming while the run goes on. How many fit in one simulated second depends on the
  // machine's load (ASan on two busy cores paints five), so the test waits for them rather than
  // timing them; frame times are the benchmark's business.
  ASSERT_TRUE(waitUntil(
      [&] { return w->runner().status().t >= 1.0 && w->frameMilliseconds().size() > 10u; }));
  w->tick();
  EXPECT_FALSE(w->runner().status().diverged);
  EXPECT_GE(w->recorded().size(), 900u);  // one row per millisecond, drained by the frames
}

TEST(MainWindow, KtSliderChangesTheSimulationWithinOneTick) {
  auto w = makeWindow();
  LabeledSlider* kt = w->parameters()->kt();
  kt->slider()->setValue(kt->slider()->value() + 100);  // as a user's drag does
  const double shown = kt->value();
  ASSERT_NE(shown, 90.0);
  // The drag posts its command at once (no debounce timer to wait for): one sync applies it.
  w->runner().sync();
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(0), shown);
  EXPECT_EQ(w->runner().appliedScenario().impedance.kt(1), shown);
}

// A control changes its own field only: values no slider can show survive other edits.
TEST(MainWindow, EditingOneControlKeepsValuesTheOthersCannotShow) {
  auto w = makeWindow(true);
  Scenario sc = builtinScenario("paper");
  sc.wall.x = 1.0;                            // beyond the position slider's ±0.4 m
  sc.impedance.kt = Eigen::Vector2d(50, 80);  // per axis; the panel shows X
  sc.wall.be = 0.0;                           // below the log slider's minimum
  ASSERT_TRUE(w->loadScenario(sc));
  QSlider* mt = w->parameters()->findChildren<LabeledSlider*>().front()->slider();
  mt->setValue(mt->value() + 50);
  settle(*w);
  const Scenario now = w->runner().appliedScenario();
  EXPECT_NE(now.impedance.mt(0), 2.0);
  EXPECT_EQ(now.wall.x, 1.0);
  EXPECT_EQ(now.impedance.kt, Eigen::Vector2d(50, 80));
  EXPECT_EQ(now.wall.be, 0.0);
  // The Kt row shows X and says that Y differs; the Mt row has nothing to say.
  EXPECT_EQ(w->parameters()->kt()->note(), "y 80");
  EXPECT_TRUE(w->parameters()->findChildren<LabeledSlider*>().front()->note().isEmpty());
}

TEST(MainWindow, CriticalButtonsSetCriticalDamping) {
  auto w = makeWindow(true);
  for (QPushButton* b : w->parameters()->findChildren<QPushButton*>())
    if (b->text() == "critical") b->click();
  settle(*w);
  const Scenario sc = w->runner().appliedScenario();
  EXPECT_NEAR(sc.impedance.dt(0), 2 * std::sqrt(2.0 * 90.0), 1e-12);  // 2 √(Mt Kt)
  EXPECT_NEAR(sc.control.kv, 2 * std::sqrt(4000.0), 1e-12);           // 2 √Kp
}

TEST(MainWindow, DraggingTheWallMovesItByTheDraggedDistance) {
  auto w = makeWindow(true);
  ArmView* view = w->armView();
  const QPoint start = view->wallFaceOnScreen().toPoint() + QPoint(0, 40);  // on the face
  const double scale = view->transform().scale;                             // [px/m]
  const double x0 = w->runner().scenario().wall.x;
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, start);
  QTest::mouseMove(view, start + QPoint(-25, 7));
  QTest::mouseMove(view, start + QPoint(-50, 12));  // the Y part must not move the wall
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, start + QPoint(-50, 12));
  settle(*w);
  const Scenario sc = w->runner().appliedScenario();
  EXPECT_NEAR(sc.wall.x, x0 - 50.0 / scale, 1e-9);
  EXPECT_EQ(sc.wall.y, 0.0);
  EXPECT_EQ(sc.wall.normal_deg, 180.0);
}

// The wall's rotate handle keeps off the end effector: an end effector within 3.5 cm of it sends
// it to the other side of the face point, and the drag there turns the wall the same way (the
// normal at the mouse's angle + 90° on that side). Here the paper's wall (normal 180°), the
// handle 6 cm above the face point, the end effector 1 cm under the handle.
TEST(MainWindow, TheWallsRotateHandleKeepsOffTheEndEffector) {
  auto w = makeWindow(true);
  ArmView* view = w->armView();
  const ViewTransform& v = view->transform();
  const QPointF above = v.toScreen(QPointF(0.2, 0.06));
  EXPECT_LT(QLineF(view->rotateHandleOnScreen(), above).length(), 0.5);
  Snapshot s = w->runner().latest();
  s.x = Eigen::Vector2d(0.2, 0.05);
  view->setFrame(s, std::nullopt);
  const QPointF below = v.toScreen(QPointF(0.2, -0.06));
  EXPECT_LT(QLineF(view->rotateHandleOnScreen(), below).length(), 0.5);
  view->setFrame(s, std::nullopt);  // it stays: the end effector is 11 cm from it now
  EXPECT_LT(QLineF(view->rotateHandleOnScreen(), below).length(), 0.5);
  // Dragged round to the lower left (225° from the face point): the normal is 225° − 90° = 135°.
  const QPoint start = view->rotateHandleOnScreen().toPoint();
  const QPoint end = v.toScreen(QPointF(0.2 - 0.05, -0.05)).toPoint();
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, start);
  QTest::mouseMove(view, end);
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, end);
  settle(*w);
  EXPECT_NEAR(w->runner().appliedScenario().wall.normal_deg, 135.0, 1.5);
}

TEST(MainWindow, TogglingTheWallRemovesTheContact) {
  auto w = makeWindow(true);
  for (int i = 0; i < 60000; ++i) w->runner().stepOnce();  // t = 6 s: pressing on the wall
  settle(*w);
  ASSERT_TRUE(w->runner().latest().contact);
  w->parameters()->wallToggle()->click();
  for (int i = 0; i < 10; ++i) w->runner().stepOnce();
  settle(*w);
  EXPECT_FALSE(w->runner().appliedScenario().wall.enabled);
  EXPECT_FALSE(w->runner().latest().contact);
  EXPECT_EQ(w->runner().latest().f.norm(), 0.0);
}

TEST(MainWindow, ExportWritesValidPngSvgAndTheCliCsv) {
  auto w = makeWindow(true);
  for (int i = 0; i < 10000; ++i) w->runner().stepOnce();  // exactly 1 s
  settle(*w);
  QTemporaryDir dir;
  ExportRequest req{dir.path(), "run", 1200, true, true, true, true};
  const QStringList files = w->exportRun(req);
  EXPECT_EQ(files.size(), 12);  // all plots (PNG, SVG), x, y, force, xy (each both), CSV, JSON
  QImage png(dir.path() + "/run-plots.png");
  EXPECT_FALSE(png.isNull());
  EXPECT_EQ(png.width(), 1200);
  EXPECT_TRUE(QSvgRenderer(dir.path() + "/run-plots.svg").isValid());
  EXPECT_FALSE(QImage(dir.path() + "/run-force.png").isNull());
  EXPECT_FALSE(QImage(dir.path() + "/run-xy.png").isNull());
  // The same run from the command line gives the same bytes.
  const QString cli_csv = dir.path() + "/cli.csv";
  ASSERT_EQ(test::runCli("run --scenario paper --duration 1 -q --csv " + cli_csv.toStdString()), 0);
  QFile a(dir.path() + "/run.csv"), b(cli_csv);
  ASSERT_TRUE(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
  const QByteArray gui = a.readAll(), cli = b.readAll();
  EXPECT_GT(gui.count('\n'), 1000);
  EXPECT_TRUE(gui == cli) << "GUI " << gui.size() << " bytes, CLI " << cli.size() << " bytes";
  EXPECT_TRUE(QFile::exists(dir.path() + "/run.json"));
}

// Right after typing a value the focus is in its field, whose line edit claims Ctrl+E (end of line
// on X11) and Ctrl+Z: the window's Export and Undo still fire; the field keeps copy and paste.
TEST(MainWindow, TheWindowsShortcutsWorkFromAFieldJustTypedIn) {
  auto w = makeWindow(/*paused=*/true);
  w->show();
  w->activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(w.get()));
  QLineEdit* field = w->parameters()->kt()->field()->findChild<QLineEdit*>();
  ASSERT_NE(field, nullptr);
  field->setFocus();
  QString opened;
  QTimer close;  // the Export dialog is modal: note it and close it
  QObject::connect(&close, &QTimer::timeout, [&] {
    if (QWidget* m = QApplication::activeModalWidget()) {
      opened = m->windowTitle();
      m->close();
    }
  });
  close.start(5);
  field->selectAll();
  QTest::keyClick(field, Qt::Key_E, Qt::ControlModifier);
  close.stop();
  EXPECT_EQ(opened, "Export");
  // What decides it: the field does not claim the window's keys in their ShortcutOverride (as
  // X11's key bindings would have it claim Ctrl+E, and every platform's Ctrl+Z), and claims its
  // own copy.
  auto claims = [&](Qt::Key key, Qt::KeyboardModifiers mods) {
    QKeyEvent ev(QEvent::ShortcutOverride, key, mods);
    ev.ignore();
    QApplication::sendEvent(field, &ev);
    return ev.isAccepted();
  };
  EXPECT_FALSE(claims(Qt::Key_E, Qt::ControlModifier));
  EXPECT_FALSE(claims(Qt::Key_Z, Qt::ControlModifier));
  EXPECT_FALSE(claims(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier));
  EXPECT_TRUE(claims(Qt::Key_C, Qt::ControlModifier));
  EXPECT_TRUE(claims(Qt::Key_A, Qt::ControlModifier));
  // Ctrl+C is the field's: it copies the selected text, and opens nothing.
  opened.clear();
  field->setFocus();
  field->selectAll();
  QTest::keyClick(field, Qt::Key_C, Qt::ControlModifier);
  EXPECT_EQ(QApplication::clipboard()->text(), field->text());
  EXPECT_TRUE(opened.isEmpty());
}

TEST(MainWindow, ExportToAnUnwritableFolderFailsCleanly) {
  auto w = makeWindow(true);
  ExportRequest req{"/nonexistent-folder", "run", 800, true, false, false, false};
  EXPECT_THROW(w->exportRun(req), std::runtime_error);
}

TEST(MainWindow, StabilityPanelShowsTheFormulas) {
  auto w = makeWindow(true);
  StabilityPanel* sp = w->stability();
  auto number = [&](const char* row) {
    return sp->text(QString::fromUtf8(row)).split(' ')[0].toDouble();
  };
  // The panel shows four significant digits: allow half a unit of the last one.
  auto near = [](double shown, double want) {
    return std::abs(shown - want) <= 5e-4 * std::abs(want);
  };
  const double mt = 2, dt = 2, kt = 90, ke = 2000, be = 0.1;
  EXPECT_TRUE(near(number("free space ωn"), std::sqrt(kt / mt)));
  EXPECT_TRUE(near(number("free space ζ"), dt / (2 * std::sqrt(mt * kt))));
  EXPECT_TRUE(near(number("contact ωn"), std::sqrt((kt + ke) / mt)));
  EXPECT_TRUE(near(number("contact ζ"), (dt + be) / (2 * std::sqrt(mt * (kt + ke)))));
  EXPECT_TRUE(near(number("Kv·h (< 2)"), 2000 * 1e-4));
  EXPECT_EQ(sp->report().verdict, Verdict::kAmber);
  // A live change updates it: Kt = 400 gives ωn = √(400/2).
  Scenario sc = w->runner().scenario();
  sc.impedance.kt.setConstant(400);
  ASSERT_TRUE(w->apply(sc));
  EXPECT_TRUE(near(number("free space ωn"), std::sqrt(200.0))) << number("free space ωn");
  // The GUI review's case: Mt = 0.01, Dt = 5000 (Dt·h/Mt = 50) diverges; the panel said stable.
  sc.impedance.mt.setConstant(0.01);
  sc.impedance.dt.setConstant(5000);
  ASSERT_TRUE(w->apply(sc));
  EXPECT_EQ(sp->report().verdict, Verdict::kRed) << sp->report().reason;
  EXPECT_GT(number("filter radius (< 1)"), 48.0);
}

TEST(MainWindow, RefusedValuesChangeNothingAndSayWhy) {
  auto w = makeWindow(true);
  Scenario bad = w->runner().scenario();
  bad.sim.step = 1e-3;  // unstable inner loop
  EXPECT_FALSE(w->apply(bad));
  settle(*w);
  EXPECT_EQ(w->runner().appliedScenario().sim.step, 1e-4);
  QString err;
  Scenario worse = builtinScenario("paper");
  worse.wall.ke = -1;
  EXPECT_FALSE(w->loadScenario(worse, &err));
  EXPECT_TRUE(err.contains("wall.ke")) << err.toStdString();
}

TEST(MainWindow, DivergenceShowsTheBanner) {
  auto w = makeWindow(true);
  Scenario sc = w->runner().scenario();
  sc.impedance.mt.setConstant(1e-3);
  sc.wall.ke = 1e8;
  ASSERT_TRUE(w->apply(sc));
  w->runner().setUnpaced(true);
  w->runner().setPaused(false);
  ASSERT_TRUE(waitUntil([&] {
    w->tick();
    return w->bannerVisible();
  }));
  EXPECT_TRUE(w->runner().status().paused);
  w->runner().reset();
  settle(*w);
  w->tick();
  EXPECT_FALSE(w->bannerVisible());
}

}  // namespace
}  // namespace implab::ui
