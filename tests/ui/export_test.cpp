// The GUI's exports go through core's one output writer: a figure through a link replaces the
// link's target, run data into a FIFO reaches its reader with no record beside it, a directory
// is refused.
#include "export.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <QImage>
#include <QPainter>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <filesystem>
#include <thread>

#include "implab/scenario_io.h"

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

}  // namespace
}  // namespace implab::ui
