// `impedance-lab-cli run --video`, as a user runs it: ffprobe (from the ffmpeg package) reads back
// the codec, the frame size and the number of frames, which must be duration × fps; bad settings
// exit 2 before anything runs; a refused target or a failing ffmpeg exits 4 and leaves no file.
// Tests that need ffmpeg skip, saying so, when it is not installed.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "ffprobe.h"
#include "temp_dir_test.h"

namespace {

namespace fs = std::filesystem;
using implab::test::Probe;

struct Result {
  int code;
  std::string out, err;
};

class Video : public implab::test::TempDirTest {
 protected:
  // Runs the CLI through the shell; `env` is put before it (e.g. "PATH=/x").
  Result run(const std::string& args, const std::string& env = "") {
    const std::string out = path("stdout"), err = path("stderr");
    const std::string cmd =
        env + " " + std::string(IMPLAB_CLI) + " " + args + " > " + out + " 2> " + err;
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(out), read(err)};
  }
  static Probe probe(const std::string& file) { return implab::test::probeVideo(file); }
  // Only the files named, besides the captured output: no temporary, nothing else.
  void expectOnly(std::initializer_list<std::string> names) {
    std::set<std::string> want(names.begin(), names.end());
    want.insert({"stdout", "stderr"});
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      EXPECT_TRUE(want.count(n)) << "unexpected file " << n;
    }
  }
  // A folder holding one executable script called ffmpeg, to stand in for it on PATH.
  std::string fakeFfmpeg(const std::string& body) {
    const fs::path bin = dir_ / "bin";
    fs::create_directories(bin);
    std::ofstream(bin / "ffmpeg") << "#!/bin/sh\n" << body << "\n";
    fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
    return bin.string();
  }

  // 0.4 s at 25 fps: 10 frames, small, quick (also under the sanitizers).
  static constexpr const char* kShort =
      "run --scenario paper --duration 0.4 --fps 25 --size 320x240";
  static constexpr long kShortFrames = 10;  // 0.4 s × 25 frames/s
};

TEST_F(Video, Mp4IsH264Yuv420pWithDurationTimesFpsFrames) {
  IMPLAB_REQUIRE_FFMPEG();
  const Result r = run(std::string(kShort) + " --video " + path("out.mp4"));
  ASSERT_EQ(r.code, 0) << r.err;
  const Probe p = probe(path("out.mp4"));
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.pix_fmt, "yuv420p");  // what ordinary players decode
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 240);
  EXPECT_EQ(p.frames, kShortFrames);
  EXPECT_NE(r.err.find("video"), std::string::npos) << r.err;
  expectOnly({"out.mp4"});
}

TEST_F(Video, WebmIsVp9) {
  IMPLAB_REQUIRE_FFMPEG();
  const Result r = run(std::string(kShort) + " --layout scene --video " + path("out.webm"));
  ASSERT_EQ(r.code, 0) << r.err;
  const Probe p = probe(path("out.webm"));
  EXPECT_EQ(p.codec, "vp9");
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 240);
  EXPECT_EQ(p.frames, kShortFrames);
  expectOnly({"out.webm"});
}

TEST_F(Video, GifHasItsFramesAndSize) {
  IMPLAB_REQUIRE_FFMPEG();
  const Result r = run(std::string(kShort) + " --video " + path("out.gif"));
  ASSERT_EQ(r.code, 0) << r.err;
  const Probe p = probe(path("out.gif"));
  EXPECT_EQ(p.codec, "gif");
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 240);
  EXPECT_EQ(p.frames, kShortFrames);
}

TEST_F(Video, FrameCountFollowsFpsAndDuration) {
  IMPLAB_REQUIRE_FFMPEG();
  // 0.3 s at 50 fps: 15 frames; a frame every 200 steps of 1e-4 s.
  const Result r = run("run --duration 0.3 --fps 50 --size 256x144 --layout scene --video " +
                       path("a.mp4") + " --csv " + path("a.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const Probe p = probe(path("a.mp4"));
  EXPECT_EQ(p.frames, 15);
  EXPECT_EQ(p.width, 256);
  EXPECT_EQ(p.height, 144);
  expectOnly({"a.mp4", "a.csv", "a.json"});  // the CSV and its record, as without --video
}

TEST_F(Video, FpsThatDoesNotDivideTheStepRateIsRefused) {
  const Result r = run("run --fps 30 --video " + path("x.mp4"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--fps = 30 does not divide the step rate of 10000 steps/s"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("25"), std::string::npos) << r.err;  // a rate that fits is named
  expectOnly({});
}

TEST_F(Video, GifFrameRateMustBeWholeHundredths) {
  const Result r = run("run --fps 40 --video " + path("x.gif"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--fps = 40 cannot be kept by a GIF"), std::string::npos) << r.err;
  expectOnly({});
}

TEST_F(Video, BadSizeLayoutOrEndingNamesTheValueAndWhatIsAllowed) {
  const std::string v = " --video " + path("x.mp4");
  Result r = run("run --size 1280" + v);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--size = '1280' must be WIDTHxHEIGHT in pixels, both even"),
            std::string::npos)
      << r.err;
  r = run("run --size 641x360" + v);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'641x360'"), std::string::npos) << r.err;
  r = run("run --size 99999x720" + v);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("width 160 to 3840"), std::string::npos) << r.err;
  r = run("run --layout plots" + v);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--layout = 'plots' must be scene or scene+plots"), std::string::npos)
      << r.err;
  r = run("run --video " + path("x.avi"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("must end in .mp4 (H.264), .webm (VP9) or .gif"), std::string::npos)
      << r.err;
  r = run("run --fps 25");  // a video option without --video
  EXPECT_EQ(r.code, 2);
  expectOnly({});
}

TEST_F(Video, MissingFfmpegExitsTwoBeforeAnythingRunsNamingThePackage) {
  fs::create_directories(dir_ / "empty");
  const Result r =
      run(std::string(kShort) + " --video " + path("x.mp4") + " --csv " + path("x.csv"),
          "PATH=" + path("empty"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("ffmpeg, which is not on PATH: install the Debian package ffmpeg"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("first contact"), std::string::npos) << "it ran: " << r.err;
  expectOnly({"empty"});
}

TEST_F(Video, FfmpegThatFailsAtTheEndExitsFourWithItsLastLinesAndNoFile) {
  const std::string bin = fakeFfmpeg(
      "cat > /dev/null\necho 'line one' >&2\necho 'fake ffmpeg: the encoder gave up' >&2\nexit 1");
  const Result r =
      run(std::string(kShort) + " --video " + path("x.mp4") + " --csv " + path("x.csv"),
          "PATH=" + bin + ":/usr/bin:/bin");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("ffmpeg failed (exit status 1)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fake ffmpeg: the encoder gave up"), std::string::npos) << r.err;
  expectOnly({"bin"});  // neither the video nor its temporary, nor the CSV
}

TEST_F(Video, FfmpegThatDiesEarlyExitsFourNotKilledBySigpipe) {
  // It reads nothing and exits: our next frame meets a closed pipe (EPIPE, not SIGPIPE).
  const std::string bin = fakeFfmpeg("echo 'fake ffmpeg: no such encoder' >&2\nexit 3");
  const Result r =
      run(std::string(kShort) + " --video " + path("x.mp4"), "PATH=" + bin + ":/usr/bin:/bin");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("ffmpeg stopped after"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exit status 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fake ffmpeg: no such encoder"), std::string::npos) << r.err;
  expectOnly({"bin"});
}

TEST_F(Video, FolderOrMissingFolderTargetExitsFour) {
  fs::create_directories(dir_ / "taken.mp4");
  Result r = run(std::string(kShort) + " --video " + path("taken.mp4"));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("cannot write '" + path("taken.mp4") + "': Is a directory"),
            std::string::npos)
      << r.err;
  r = run(std::string(kShort) + " --video " + path("nowhere/x.mp4"));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("the folder '" + path("nowhere") + "' does not exist"), std::string::npos)
      << r.err;
  expectOnly({"taken.mp4"});
}

TEST_F(Video, SymlinkIsFollowedAndItsFileReplaced) {
  IMPLAB_REQUIRE_FFMPEG();
  std::ofstream(path("real.mp4")) << "an older file";
  fs::create_symlink("real.mp4", dir_ / "link.mp4");
  const Result r = run(std::string(kShort) + " --video " + path("link.mp4"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.mp4"));
  const Probe p = probe(path("real.mp4"));
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.frames, kShortFrames);
  expectOnly({"real.mp4", "link.mp4"});
}

TEST_F(Video, FifoIsWrittenDirectlyAsAStream) {
  IMPLAB_REQUIRE_FFMPEG();
  ASSERT_EQ(::mkfifo(path("pipe.mp4").c_str(), 0600), 0);
  // A reader on the FIFO copies the stream to a file while the CLI writes it.
  const std::string cmd = "sh -c 'timeout 60 cat " + path("pipe.mp4") + " > " + path("got.mp4") +
                          " & " + IMPLAB_CLI + " " + kShort + " --video " + path("pipe.mp4") +
                          " 2> " + path("stderr") + "; rc=$?; wait; exit $rc'";
  const int status = std::system(cmd.c_str());
  ASSERT_EQ(WEXITSTATUS(status), 0) << read(path("stderr"));
  const Probe p = probe(path("got.mp4"));  // fragmented MP4: readable without seeking back
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.frames, kShortFrames);
  expectOnly({"pipe.mp4", "got.mp4"});
}

}  // namespace
