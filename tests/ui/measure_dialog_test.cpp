// Tools > Measure impedance…, offscreen: the dialog's fit equals `impedance-lab-cli measure`'s
// JSON fit for the same scenario, axis and probe, exactly, and its Export writes the CLI's CSV and
// record byte for byte; the live run goes on meanwhile; Cancel stops a measurement and leaves no
// result; bad settings name the option.
#include "measure_dialog.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <QAction>
#include <QDir>
#include <QFile>
#include <QImage>
#include <QMenuBar>
#include <QMessageBox>
#include <QTemporaryDir>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "main_window.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

using test::readAll;
using test::waitUntil;

// Short probes: the test stays quick under the sanitizers.
MeasureOptions shortProbe(int axis, ProbeKind kind) {
  MeasureOptions o;
  o.axis = axis;
  o.probe = kind;
  o.duration = 2.0;
  o.f0 = 0.5;
  o.f1 = 20.0;
  o.tail = 1.5;
  o.points = 25;
  return o;
}

MeasureDialog* openFromTheMenu(MainWindow& w) {
  for (QAction* a : w.menuBar()->actions())
    if (a->text() == "&Tools")
      for (QAction* b : a->menu()->actions())
        if (b->text() == QString::fromUtf8("Measure impedance…")) b->trigger();
  return w.findChild<MeasureDialog*>();
}

void expectSameAsCli(MainWindow& w, MeasureDialog* dlg, const std::string& cli_args) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const double t_before = w.runner().status().t;
  dlg->start();
  ASSERT_TRUE(dlg->running());
  ASSERT_TRUE(waitUntil([&] { return !dlg->running(); }, 120000)) << "still measuring";
  ASSERT_TRUE(dlg->result()) << dlg->statusText().toStdString();
  EXPECT_GT(w.runner().status().t, t_before);  // the live run went on

  QDir().mkpath(dir.path() + "/cli");
  QDir().mkpath(dir.path() + "/gui");
  const QString cli_csv = dir.path() + "/cli/bode.csv", gui_csv = dir.path() + "/gui/bode.csv";
  const std::string args =
      "measure -q --scenario paper " + cli_args + " --out " + cli_csv.toStdString();
  ASSERT_EQ(test::runCli(args), 0) << args;
  const nlohmann::json cli = nlohmann::json::parse(readAll(dir.path() + "/cli/bode.json").data());
  const ImpedanceFit& fit = dlg->result()->fit;
  EXPECT_EQ(fit.m, cli["fit"]["m"].get<double>());
  EXPECT_EQ(fit.d, cli["fit"]["d"].get<double>());
  EXPECT_EQ(fit.k, cli["fit"]["k"].get<double>());
  EXPECT_EQ(fit.r2, cli["fit"]["r2"].get<double>());
  EXPECT_EQ(fit.samples, cli["fit"]["samples"].get<long>());

  const QStringList written = dlg->exportTo(gui_csv);
  EXPECT_EQ(written.size(), 3);
  const QByteArray csv = readAll(gui_csv);
  ASSERT_FALSE(csv.isEmpty());
  EXPECT_EQ(csv, readAll(cli_csv));  // byte for byte
  EXPECT_EQ(readAll(dir.path() + "/gui/bode.json"), readAll(dir.path() + "/cli/bode.json"));
  const QImage png(dir.path() + "/gui/bode.png");
  EXPECT_EQ(png.width(), 1200);
}

TEST(MeasureDialog, FitAndExportEqualTheClisForAChirpAlongX) {
  auto w = test::makeWindow(/*paused=*/false);
  MeasureDialog* dlg = openFromTheMenu(*w);
  ASSERT_NE(dlg, nullptr);
  EXPECT_TRUE(dlg->isVisible());
  dlg->setOptions(shortProbe(0, ProbeKind::kChirp));
  expectSameAsCli(*w, dlg,
                  "--axis x --probe chirp --sweep 2 --f0 0.5 --f1 20 --tail 1.5 --points 25");
  // The paper's gains: the fit comes close to the target (the inner loop softens it ~1 %).
  EXPECT_NEAR(dlg->result()->fit.k, 90.0, 0.05 * 90.0);
}

TEST(MeasureDialog, FitAndExportEqualTheClisForAStepAlongY) {
  auto w = test::makeWindow(/*paused=*/true);
  MeasureDialog* dlg = w->openMeasureDialog();
  MeasureOptions o = shortProbe(1, ProbeKind::kStep);
  o.amplitude = 0.5;
  dlg->setOptions(o);
  w->runner().togglePause();  // running: the measurement works on a copy
  expectSameAsCli(*w, dlg,
                  "--axis y --probe step --amplitude 0.5 --f0 0.5 --f1 20 --tail 1.5 --points 25");
}

TEST(MeasureDialog, CancelStopsTheMeasurementAndLeavesNoResult) {
  auto w = test::makeWindow(/*paused=*/true);
  MeasureDialog* dlg = w->openMeasureDialog();
  MeasureOptions o;  // the full default probe: 30 s of sweep and 16 s of tail
  dlg->setOptions(o);
  dlg->start();
  ASSERT_TRUE(waitUntil([&] { return dlg->progress() > 0.0; }));
  dlg->cancel();
  ASSERT_TRUE(waitUntil([&] { return !dlg->running(); }));
  EXPECT_LT(dlg->progress(), 0.9);
  EXPECT_FALSE(dlg->result());
  EXPECT_TRUE(dlg->statusText().startsWith("Cancelled")) << dlg->statusText().toStdString();
}

// Export… asks before replacing the record, the CSV or the figure, default No, as File ▸ Export
// does; and it never replaces the scenario file the program opened, which the record beside a
// CSV of the same name would be.
TEST(MeasureDialog, ExportAsksBeforeReplacingAndKeepsTheScenarioFile) {
  auto w = test::makeWindow(/*paused=*/true);
  QTemporaryDir dir;
  const QString scenario = dir.filePath("sc.json");
  {
    QFile f(scenario);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(QByteArray::fromStdString(w->scenarioFileText()));
  }
  QString err;
  ASSERT_TRUE(w->openScenarioFile(scenario, &err)) << err.toStdString();
  const QByteArray scenario_bytes = readAll(scenario);
  MeasureDialog* dlg = w->openMeasureDialog();
  dlg->setOptions(shortProbe(0, ProbeKind::kStep));
  dlg->start();
  ASSERT_TRUE(waitUntil([&] { return !dlg->running(); }, 120000));
  ASSERT_TRUE(dlg->result()) << dlg->statusText().toStdString();

  // sc.csv's record is sc.json, the scenario file: refused, nothing written, whatever the answer.
  {
    test::AnswerMessageBoxes yes(dlg, QMessageBox::Yes);
    EXPECT_FALSE(dlg->exportInteractive(dir.filePath("sc.csv")));
    ASSERT_EQ(yes.texts.size(), 1);
    EXPECT_TRUE(yes.texts.front().contains("is the scenario file"))
        << yes.texts.front().toStdString();
  }
  EXPECT_EQ(readAll(scenario), scenario_bytes);
  EXPECT_FALSE(QFile::exists(dir.filePath("sc.csv")));
  EXPECT_FALSE(QFile::exists(dir.filePath("sc.png")));

  // bode.png exists: No keeps it and writes nothing; Yes replaces it and writes all three.
  const QString png = dir.filePath("bode.png");
  {
    QFile f(png);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("mine");
  }
  {
    test::AnswerMessageBoxes no(dlg, QMessageBox::No);
    EXPECT_FALSE(dlg->exportInteractive(dir.filePath("bode.csv")));
    ASSERT_EQ(no.texts.size(), 1);
    EXPECT_TRUE(no.texts.front().contains("bode.png")) << no.texts.front().toStdString();
  }
  EXPECT_EQ(readAll(png), QByteArray("mine"));
  EXPECT_FALSE(QFile::exists(dir.filePath("bode.csv")));
  EXPECT_FALSE(QFile::exists(dir.filePath("bode.json")));
  {
    test::AnswerMessageBoxes yes(dlg, QMessageBox::Yes);
    EXPECT_TRUE(dlg->exportInteractive(dir.filePath("bode.csv")));
  }
  EXPECT_TRUE(QImage(png).width() > 0);
  EXPECT_TRUE(readAll(dir.filePath("bode.csv")).startsWith("frequency_hz,"));
  EXPECT_TRUE(readAll(dir.filePath("bode.json")).contains("\"fit\""));
  EXPECT_EQ(readAll(scenario), scenario_bytes);
}

TEST(MeasureDialog, BadSettingsNameTheOptionAndMeasureNothing) {
  auto w = test::makeWindow(/*paused=*/true);
  MeasureDialog* dlg = w->openMeasureDialog();
  MeasureOptions o = shortProbe(0, ProbeKind::kChirp);
  o.f0 = 30.0;  // above f1
  dlg->setOptions(o);
  dlg->start();
  ASSERT_TRUE(waitUntil([&] { return !dlg->running(); }));
  EXPECT_FALSE(dlg->result());
  EXPECT_TRUE(dlg->statusText().contains("f1 = 20")) << dlg->statusText().toStdString();
  EXPECT_THROW(dlg->exportTo("/tmp/never.csv"), std::runtime_error);
}

}  // namespace
}  // namespace implab::ui
