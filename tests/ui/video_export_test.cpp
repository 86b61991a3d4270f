// File ▸ Export video… as a user drives it, offscreen: it replays the run headless and writes the
// chosen range with range × fps frames (read back by ffprobe); Cancel in the progress dialog
// leaves no file and no temporary; neither touches the live run (no command reaches its runner).
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QMessageBox>
#include <QProgressDialog>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>

#include "ffprobe.h"
#include "implab/ffmpeg_encoder.h"
#include "implab/scenario_io.h"
#include "main_window.h"
#include "video_export_dialog.h"
#include "video_recorder.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

std::unique_ptr<MainWindow> runningWindow(double until_t) {
  MainWindow::Options o;
  o.scenario = builtinScenario("paper");
  o.use_settings = false;
  auto w = std::make_unique<MainWindow>(o);
  w->resize(1400, 900);
  w->show();
  QElapsedTimer clock;
  clock.start();
  while (w->runner().status().t < until_t && clock.elapsed() < 30000) {
    QApplication::processEvents(QEventLoop::AllEvents, 5);
    QThread::msleep(1);
  }
  return w;
}

QStringList filesIn(const QString& dir) {
  return QDir(dir).entryList(QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot | QDir::Hidden);
}

TEST(VideoExport, WritesTheChosenRangeWithRangeTimesFpsFrames) {
  IMPLAB_REQUIRE_FFMPEG();
  auto w = runningWindow(0.6);
  ASSERT_GE(w->runner().status().t, 0.6);
  QTemporaryDir dir;
  const QString file = dir.filePath("range.mp4");
  VideoExportDialog dlg(w->videoReplay(), w->runner().latest().t, w.get());
  dlg.setPath(file);
  dlg.setFps(25);
  dlg.setFrameSize({320, 240});
  dlg.setRange(0.2, 0.6);
  const long commands = w->runner().commandsPosted();
  ASSERT_TRUE(dlg.exportVideo()) << dlg.error().toStdString();
  EXPECT_EQ(w->runner().commandsPosted(), commands) << "the export sent commands to the live run";
  EXPECT_FALSE(w->runner().status().paused);
  const implab::test::Probe p = implab::test::probeVideo(file.toStdString());
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 240);
  EXPECT_EQ(p.frames, 10);  // (0.6 − 0.2) s × 25 frames/s
  EXPECT_EQ(filesIn(dir.path()), QStringList{"range.mp4"});
}

TEST(VideoExport, CancelLeavesNoFileAndNoTemporaryAndTheLiveRunGoesOn) {
  IMPLAB_REQUIRE_FFMPEG();
  auto w = runningWindow(1.0);
  QTemporaryDir dir;
  VideoExportDialog dlg(w->videoReplay(), 1.0, w.get());
  dlg.setPath(dir.filePath("cancelled.mp4"));
  dlg.setFps(25);
  dlg.setFrameSize({320, 240});
  dlg.setRange(0.0, 1.0);  // 25 frames; Cancel is pressed after the third
  long seen = 0;
  QTimer press;
  QObject::connect(&press, &QTimer::timeout, [&] {
    auto* progress = dlg.findChild<QProgressDialog*>();
    if (!progress || !progress->isVisible()) return;
    seen = std::max<long>(seen, progress->value());
    if (progress->value() >= 3) progress->cancel();
  });
  press.start(1);
  const long commands = w->runner().commandsPosted();
  const double t_before = w->runner().status().t;
  EXPECT_FALSE(dlg.exportVideo());
  press.stop();
  EXPECT_TRUE(dlg.cancelled()) << dlg.error().toStdString();
  EXPECT_GE(seen, 3);
  EXPECT_LT(seen, 25) << "it was not cancelled before the end";
  EXPECT_TRUE(filesIn(dir.path()).isEmpty()) << filesIn(dir.path()).join(", ").toStdString();
  EXPECT_EQ(w->runner().commandsPosted(), commands);
  EXPECT_FALSE(w->runner().status().paused);
  EXPECT_GT(w->runner().status().t, t_before);  // it kept running meanwhile
}

// Export asks before it replaces a file, default No, as File ▸ Export does, whether the name was
// typed or chosen; and it never replaces the scenario file the program opened or saved. Neither
// answer needs ffmpeg: nothing is rendered.
TEST(VideoExport, AnExistingFileIsReplacedOnlyWhenTheUserSaysSo) {
  auto w = runningWindow(0.1);
  QTemporaryDir dir;
  const QString path = dir.filePath("v.gif");
  {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("dummy\n");
  }
  VideoExportDialog dlg(w->videoReplay(), 0.1, w.get());
  dlg.setPath(path);
  dlg.setFps(25);
  dlg.setFrameSize({320, 240});
  dlg.setRange(0.0, 0.08);
  {
    test::AnswerMessageBoxes no(&dlg, QMessageBox::No);
    static_cast<QDialog&>(dlg).accept();
    ASSERT_EQ(no.texts.size(), 1);
    EXPECT_TRUE(no.texts.front().contains("v.gif")) << no.texts.front().toStdString();
  }
  EXPECT_EQ(test::readAll(path), QByteArray("dummy\n"));
  EXPECT_EQ(dlg.result(), 0) << "the dialog stays open";
  dlg.setKeep(path);  // the scenario file, however unlikely its name
  {
    test::AnswerMessageBoxes yes(&dlg, QMessageBox::Yes);
    static_cast<QDialog&>(dlg).accept();
    ASSERT_EQ(yes.texts.size(), 1);
    EXPECT_TRUE(yes.texts.front().contains("is the scenario file"))
        << yes.texts.front().toStdString();
  }
  EXPECT_EQ(test::readAll(path), QByteArray("dummy\n"));
}

TEST(VideoExport, RefusesAFrameRateThatDoesNotDivideTheStepRate) {
  auto w = runningWindow(0.1);
  QTemporaryDir dir;
  VideoExportDialog dlg(w->videoReplay(), 0.1, w.get());
  dlg.setPath(dir.filePath("x.mp4"));
  dlg.setFps(30);
  EXPECT_FALSE(dlg.exportVideo());
  EXPECT_FALSE(dlg.cancelled());
  EXPECT_TRUE(dlg.error().contains("--fps = 30 does not divide the step rate"))
      << dlg.error().toStdString();
  EXPECT_TRUE(filesIn(dir.path()).isEmpty());
}

// The decoded frames' checksums (ffmpeg's framemd5, its comment lines dropped): equal lists mean
// the same pictures, whatever the container wrote around them.
std::vector<std::string> frameChecksums(const std::string& file) {
  std::vector<std::string> out;
  FILE* f = ::popen(("ffmpeg -v error -i '" + file + "' -f framemd5 - 2>/dev/null").c_str(), "r");
  if (!f) return out;
  char line[512];
  while (std::fgets(line, sizeof line, f))
    if (line[0] != '#') out.emplace_back(line);
  ::pclose(f);
  return out;
}

VideoSettings smallVideo(const std::string& path) {
  VideoSettings v;
  v.path = path;
  v.format = videoFormatForPath(path);
  v.fps = 25;
  v.width = 320;
  v.height = 240;
  return v;
}

// A replay's video of [t0, t1) at 25 frames/s, 320 × 240: whether it was written, the frames the
// recorder counted and the decoded frames' checksums.
struct ReplayFrames {
  bool written = false;
  long frames = 0;
  std::vector<std::string> checksums;
};
ReplayFrames replayFrames(const Replay& r, double t0, double t1) {
  QTemporaryDir dir;
  const std::string path = dir.filePath("v.mp4").toStdString();
  const ReplayResult result = recordReplay(r, smallVideo(path), t0, t1, *findOnPath("ffmpeg"), {});
  return {result.written, result.frames,
          result.written ? frameChecksums(path) : std::vector<std::string>{}};
}

Event setAt(long step, const std::string& key, double value) {
  Event e = Event::assign({{key, value}});
  e.step = step;
  return e;
}

// After a Reset the timeline shows the run since it, from t = 0: that is the run the video
// records. The replay used to stop the whole experiment at t1, so a range late in the new run got
// no frame at all (an empty file), and an early one got the run before the reset.
TEST(VideoExport, AfterAResetTheVideoIsOfTheRunSinceIt) {
  IMPLAB_REQUIRE_FFMPEG();
  // Kt 30 from 0.1 s, then a reset at 0.5 s: the run after it starts over with Kt 30.
  Event reset;
  reset.kind = Event::Kind::kReset;
  reset.step = 5000;
  const Replay with_reset{builtinScenario("paper"), {setAt(1000, "impedance.kt", 30.0), reset}};
  Scenario kt30 = builtinScenario("paper");
  kt30.impedance.kt = Eigen::Vector2d(30, 30);
  const Replay fresh{kt30, {}};
  const ReplayFrames a = replayFrames(with_reset, 0.2, 0.6), b = replayFrames(fresh, 0.2, 0.6);
  ASSERT_TRUE(a.written);
  ASSERT_TRUE(b.written);
  EXPECT_EQ(a.frames, 10);  // (0.6 − 0.2) s × 25 frames/s
  ASSERT_EQ(a.checksums.size(), 10u);
  EXPECT_EQ(a.checksums, b.checksums) << "the frames are not those of the run since the reset";
}

// A live change draws from its step on: the wall moved to X = 0.15 m at t = 0.2 s is drawn there
// in the frames after it, as in a run that had it there from the start (the arm is in free space
// at 0.1 m before 0.4 s, so the runs agree). The scene used to keep the wall of t = 0.
TEST(VideoExport, TheSceneDrawsTheValuesInForce) {
  IMPLAB_REQUIRE_FFMPEG();
  const Replay moved{builtinScenario("paper"), {setAt(2000, "wall.x", 0.15)}};
  Scenario there = builtinScenario("paper");
  there.wall.x = 0.15;
  const ReplayFrames a = replayFrames(moved, 0.24, 0.4), b = replayFrames({there, {}}, 0.24, 0.4);
  ASSERT_TRUE(a.written);
  ASSERT_TRUE(b.written);
  ASSERT_EQ(a.checksums.size(), 4u);
  EXPECT_EQ(a.checksums, b.checksums) << "the scene does not draw the wall in force";
}

// A replay that diverges before the range's end writes no file and says where it ended.
TEST(VideoExport, AReplayThatEndsEarlyWritesNothingAndSaysWhy) {
  IMPLAB_REQUIRE_FFMPEG();
  const std::string ffmpeg = *findOnPath("ffmpeg");
  QTemporaryDir dir;
  Scenario sc = builtinScenario("paper");
  sc.impedance.mt = Eigen::Vector2d(0.001, 0.001);
  sc.wall.ke = 1e8;  // diverges at t = 9.68 s (the CLI's run of these values says so)
  const std::string a = dir.filePath("a.mp4").toStdString();
  try {
    recordReplay({sc, {}}, smallVideo(a), 9.6, 9.8, ffmpeg, {});
    ADD_FAILURE() << "a diverging replay wrote a video";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no video was written"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(filesIn(dir.path()).isEmpty());
}

}  // namespace
}  // namespace implab::ui
