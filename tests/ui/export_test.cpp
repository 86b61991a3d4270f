// The GUI's exports go through core's one output writer: a figure through a link replaces the
// link's target, run data into a FIFO reaches its reader with no record beside it, a directory
// is refused. File > Export asks once before it replaces files, and never replaces the scenario
// file the program opened, however the folder is spelt.
#include "export.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <QDir>
#include <QFile>
#include <QImage>
#include <QPainter>
#include <QStatusBar>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <filesystem>
#include <string_view>
#include <thread>

#include "implab/scenario_io.h"
#include "kept_runs.h"
#include "main_window.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

namespace fs = std::filesystem;

void paintSquare(QPainter* p, const QRectF& r) { p->fillRect(r.adjusted(5, 5, -5, -5), Qt::blue); }

TEST(Export, AFigureThroughALinkReplacesItsTargetAndTheLinkStays) {
  QTemporaryDir dir;
  const fs::path root = dir.path().toStdString();
  fs::create_directories(root / "figs");
  fs::create_symlink("figs/real.png", root / "latest.png");
  fs::create_symlink("figs/real.svg", root / "latest.svg");
  savePng(dir.path() + "/latest.png", QSize(40, 30), paintSquare);
  saveSvg(dir.path() + "/latest.svg", QSize(40, 30), "square", paintSquare);
  EXPECT_TRUE(fs::is_symlink(root / "latest.png"));
  EXPECT_TRUE(fs::is_symlink(root / "latest.svg"));
  const QImage png(QString::fromStdString((root / "figs" / "real.png").string()));
  EXPECT_EQ(png.width(), 40);
  EXPECT_EQ(png.pixelColor(20, 15), QColor(Qt::blue));
  EXPECT_TRUE(
      QSvgRenderer(QString::fromStdString((root / "figs" / "real.svg").string())).isValid());
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(root / "figs")) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"real.png", "real.svg"})) << "no temporary left";
}

TEST(Export, RunDataIntoAFifoReachesItsReaderWithNoRecordBesideIt) {
  QTemporaryDir dir;
  const std::string fifo = dir.path().toStdString() + "/run.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    char buf[4096];
    for (ssize_t n; fd >= 0 && (n = ::read(fd, buf, sizeof buf)) > 0;) got.append(buf, size_t(n));
    if (fd >= 0) ::close(fd);
  });
  Scenario sc = builtinScenario("paper");
  Simulator sim(sc);
  std::vector<Snapshot> rows{sim.snapshot()};
  for (int k = 0; k < 9; ++k) {
    sim.step();
    rows.push_back(sim.snapshot());
  }
  QStringList written;
  try {
    written = saveRunData(QString::fromStdString(fifo), sc, rows, 1e-4);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
    ::close(::open(fifo.c_str(), O_WRONLY | O_NONBLOCK));  // lets the reader return
  }
  reader.join();
  EXPECT_EQ(written, QStringList{QString::fromStdString(fifo)});
  EXPECT_EQ(std::count(got.begin(), got.end(), '\n'), 1 + 10);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  EXPECT_FALSE(fs::exists(dir.path().toStdString() + "/run.json"));
}

TEST(Export, ADirectoryIsRefusedAndLeftAlone) {
  QTemporaryDir dir;
  const QString sub = dir.path() + "/shot.png";
  fs::create_directories(sub.toStdString());
  try {
    savePng(sub, QSize(10, 10), paintSquare);
    FAIL() << "wrote over a directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + sub.toStdString() + "'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_empty(sub.toStdString()));
}

QByteArray bytesOf(const QString& path) { return test::readAll(path); }

void writeText(const QString& path, const QByteArray& text) {
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(text);
}

TEST(ExportDialog, AnExistingFileIsReplacedOnlyWhenTheUserAgrees) {
  auto w = test::makeWindow(/*paused=*/true);
  test::steps(*w, 1000);
  QTemporaryDir dir;
  const QString csv = dir.filePath("sweep.csv"), record = dir.filePath("sweep.json");
  writeText(csv, "the sweep panel's map\n");  // the run is named as a file already there
  const ExportRequest req{dir.path(), "sweep", 400, true, false, false, true};
  EXPECT_EQ(exportFiles(req, false).all(),
            (QStringList{dir.filePath("sweep-plots.png"), csv, record}));
  {
    test::AnswerMessageBoxes no(w.get(), QMessageBox::No);
    EXPECT_TRUE(w->exportInteractive(req).isEmpty());
    EXPECT_EQ(no.texts,
              QStringList{QString("Replace the existing file sweep.csv in %1?").arg(dir.path())});
  }
  EXPECT_EQ(bytesOf(csv), "the sweep panel's map\n");
  EXPECT_EQ(QDir(dir.path()).entryList(QDir::Files), QStringList{"sweep.csv"}) << "nothing written";
  EXPECT_EQ(w->statusBar()->currentMessage(),
            QString("Nothing exported: kept the existing file in %1 (sweep.csv)").arg(dir.path()));
  {
    test::AnswerMessageBoxes yes(w.get(), QMessageBox::Yes);
    EXPECT_EQ(w->exportInteractive(req).size(), 3);
    EXPECT_EQ(yes.texts.size(), 1);
  }
  EXPECT_TRUE(bytesOf(csv).startsWith("t,")) << bytesOf(csv).left(40).toStdString();
  EXPECT_TRUE(QFile::exists(record));
  EXPECT_EQ(w->statusBar()->currentMessage(), QString("Exported 3 files to %1").arg(dir.path()));
  // Exporting the name again: one question for all three, which stay as they are on No.
  const QByteArray before = bytesOf(csv);
  test::steps(*w, 500);
  {
    test::AnswerMessageBoxes no(w.get(), QMessageBox::No);
    EXPECT_TRUE(w->exportInteractive(req).isEmpty());
    EXPECT_EQ(no.texts, QStringList{QString("Replace 3 existing files in %1? sweep-plots.png, "
                                            "sweep.csv, sweep.json")
                                        .arg(dir.path())});
  }
  EXPECT_EQ(bytesOf(csv), before);
  EXPECT_EQ(w->statusBar()->currentMessage(),
            QString("Nothing exported: kept 3 existing files in %1 (sweep-plots.png, sweep.csv, "
                    "sweep.json)")
                .arg(dir.path()));
  // A new name asks nothing.
  test::AnswerMessageBoxes none(w.get(), QMessageBox::No);
  EXPECT_EQ(w->exportInteractive({dir.path(), "fresh", 400, false, false, false, true}).size(), 2);
  EXPECT_TRUE(none.texts.isEmpty()) << none.texts.join(" | ").toStdString();
}

TEST(ExportDialog, TheOpenedScenarioFileIsNeverReplacedHoweverItIsSpelt) {
  auto w = test::makeWindow(/*paused=*/true);
  test::steps(*w, 500);
  QTemporaryDir dir;
  const fs::path root = dir.path().toStdString();
  const QString scenario = dir.filePath("tune.json");
  writeText(scenario, QByteArray::fromStdString(w->scenarioFileText()));
  QString err;
  ASSERT_TRUE(w->openScenarioFile(scenario, &err)) << err.toStdString();
  EXPECT_EQ(w->scenarioFile(), scenario);
  const QByteArray kept = bytesOf(scenario);
  fs::create_directories(root / "sub");
  fs::create_symlink(root, root / "alias");
  fs::create_hard_link(root / "tune.json", root / "copy.json");
  // The record beside tune.csv is tune.json: through "sub/..", a link to the folder, a hard link.
  const QString folders[] = {dir.path(), dir.filePath("sub/.."), dir.filePath("alias"), dir.path()};
  const QString names[] = {"tune", "tune", "tune", "copy"};
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(folders[i].toStdString() + " / " + names[i].toStdString());
    const ExportRequest req{folders[i], names[i], 400, false, false, false, true};
    const QString record = folders[i] + "/" + names[i] + ".json";
    test::AnswerMessageBoxes yes(w.get(), QMessageBox::Yes);  // a user who would agree to all
    EXPECT_TRUE(w->exportInteractive(req).isEmpty());
    const QString why = QString(
                            "'%1' is the scenario file '%2': exporting would replace it. "
                            "Give the run another name or folder.")
                            .arg(record, scenario);
    EXPECT_EQ(yes.texts, QStringList{why});
    // The status bar shows as much as fits left of its read-outs, ending in "…" when cut; its
    // tooltip has the whole text.
    EXPECT_EQ(w->statusBar()->toolTip(), "Nothing exported: " + why);
    const QString shown = w->statusBar()->currentMessage();
    EXPECT_TRUE(shown == "Nothing exported: " + why ||
                (shown.endsWith(QChar(0x2026)) &&
                 ("Nothing exported: " + why).startsWith(shown.chopped(1))))
        << shown.toStdString();
    EXPECT_EQ(bytesOf(scenario), kept);
    EXPECT_FALSE(QFile::exists(folders[i] + "/" + names[i] + ".csv")) << "nothing written";
  }
  // Figures alone under that name leave it be: tune-plots.png is another file.
  EXPECT_EQ(w->exportInteractive({dir.path(), "tune", 400, true, false, false, false}).size(), 1);
  EXPECT_EQ(bytesOf(scenario), kept);
}

// The figures of an export have no kept-runs strip: a legend above their charts names the kept runs
// shown, each name whole however long, in the all-plots figure and in each plot's.
TEST(Export, TheFiguresLegendsNameTheKeptRuns) {
  auto w = test::makeWindow(/*paused=*/true);
  test::steps(*w, 2000);
  Experiment e{builtinScenario("paper"), {}};
  e.scenario.sim.duration = 0.2;
  w->keptRuns()->keep(e, "keptA");
  w->keptRuns()->keep(e, "keptB");
  const QString long_name = QString::fromUtf8("wall.x 0.2→0.1148 (57 changes) Kt 90→45 @6.01 s");
  w->keptRuns()->keep(e, long_name);
  ASSERT_TRUE(test::waitUntil([&] { return w->keptRuns()->runs().size() == 3; }));
  QApplication::processEvents();
  QTemporaryDir dir;
  const QStringList files = w->exportRun({dir.path(), "k", 800, false, true, true, false});
  for (const char* name : {"k-plots.svg", "k-x.svg", "k-force.svg"}) {
    const QByteArray svg = test::readAll(dir.filePath(name));
    ASSERT_FALSE(svg.isEmpty()) << name;
    EXPECT_TRUE(svg.contains("keptA")) << name;
    EXPECT_TRUE(svg.contains("keptB")) << name;
    // Whole, not "wall.x 0.2→0.11…": in the legend above the charts (and in the all-plots
    // figure also in the XY path's legend beside them).
    EXPECT_EQ(svg.count(">" + long_name.toUtf8() + "<"),
              std::string_view(name) == "k-plots.svg" ? 2 : 1)
        << name;
  }
}

}  // namespace
}  // namespace implab::ui
