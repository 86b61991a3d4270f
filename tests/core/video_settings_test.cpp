// The video's frame grid and settings: a frame every 1/(fps·h) steps, exactly; frames of [t0, t1)
// counted from the grid; every refusal names the value and what is allowed.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "implab/scenario.h"
#include "implab/video.h"

namespace implab {
namespace {

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "video");
    return e.what();
  }
  return "";
}

TEST(VideoSettings, FrameStrideIsStepsPerFrame) {
  EXPECT_EQ(frameStride(50, 1e-4), 200);  // 10000 steps/s ÷ 50 frames/s
  EXPECT_EQ(frameStride(25, 1e-4), 400);
  EXPECT_EQ(frameStride(100, 1e-4), 100);
  EXPECT_EQ(frameStride(50, 2e-4), 100);
  EXPECT_EQ(frameStride(40, 5e-4), 50);
}

TEST(VideoSettings, AFrameRateThatDoesNotDivideTheStepRateIsRefusedWithRatesThatFit) {
  const std::string m = refusal([] { frameStride(30, 1e-4); });
  EXPECT_NE(m.find("--fps = 30 does not divide the step rate of 10000 steps/s"), std::string::npos)
      << m;
  EXPECT_NE(m.find("20, 25, 40, 50, 80 or 100"), std::string::npos) << m;
  EXPECT_NE(refusal([] { frameStride(0, 1e-4); }).find("out of range: allowed 1 to 120"),
            std::string::npos);
  EXPECT_NE(refusal([] { frameStride(121, 1e-4); }), "");
}

TEST(VideoSettings, FrameRangeCountsTheGridInsideTheRange) {
  FrameRange r = frameRange(0.0, 0.4, 25, 1e-4);
  EXPECT_EQ(r.first_step, 0);
  EXPECT_EQ(r.count, 10);  // 0.4 s × 25 frames/s
  r = frameRange(0.0, 15.0, 50, 1e-4);
  EXPECT_EQ(r.count, 750);
  r = frameRange(0.2, 0.6, 25, 1e-4);  // frames at 0.20, 0.24, ..., 0.56
  EXPECT_EQ(r.first_step, 2000);
  EXPECT_EQ(r.count, 10);
  r = frameRange(0.21, 0.6, 25, 1e-4);  // the first grid time at or after 0.21 is 0.24
  EXPECT_EQ(r.first_step, 2400);
  EXPECT_EQ(r.count, 9);
  r = frameRange(0.0, 0.41, 25, 1e-4);  // 0.40 is inside [0, 0.41): 11 frames
  EXPECT_EQ(r.count, 11);
  EXPECT_EQ(frameRange(0.5, 0.5, 25, 1e-4).count, 0);
}

TEST(VideoSettings, SizeLayoutAndEnding) {
  int w = 0, h = 0;
  parseVideoSize("1280x720", &w, &h);
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 720);
  for (const char* bad : {"1280", "1280x", "x720", "1280x720x3", "641x360", "100x100", "4000x2000",
                          "1280 x 720", "1280x720p"})
    EXPECT_NE(refusal([&] { parseVideoSize(bad, &w, &h); }).find(std::string("'") + bad + "'"),
              std::string::npos)
        << bad;
  EXPECT_EQ(parseVideoLayout("scene"), VideoLayout::kScene);
  EXPECT_EQ(parseVideoLayout("scene+plots"), VideoLayout::kScenePlots);
  EXPECT_NE(refusal([] { parseVideoLayout("plots"); }).find("must be scene or scene+plots"),
            std::string::npos);
  EXPECT_EQ(videoFormatForPath("a/b.mp4"), VideoFormat::kMp4);
  EXPECT_EQ(videoFormatForPath("b.webm"), VideoFormat::kWebm);
  EXPECT_EQ(videoFormatForPath("b.gif"), VideoFormat::kGif);
  EXPECT_NE(refusal([] { videoFormatForPath("b.avi"); }).find("'b.avi' must end in .mp4"),
            std::string::npos);
}

TEST(VideoSettings, GifLimits) {
  VideoSettings v;
  v.path = "a.gif";
  v.format = VideoFormat::kGif;
  v.width = 640;
  v.height = 360;
  v.fps = 25;  // 4 hundredths of a second per frame
  EXPECT_NO_THROW(validate(v, 1e-4, 200));
  v.fps = 40;  // 2.5 hundredths: not a GIF delay
  EXPECT_NE(refusal([&] { validate(v, 1e-4, 200); }).find("cannot be kept by a GIF"),
            std::string::npos);
  v.fps = 50;
  // 640 × 360 × 4 bytes = 921600 bytes a frame: 1085 frames fit in 1e9 bytes, 1086 do not.
  EXPECT_NO_THROW(validate(v, 1e-4, 1085));
  EXPECT_NE(refusal([&] { validate(v, 1e-4, 1100); }).find("keeps in memory"), std::string::npos);
  EXPECT_NE(refusal([&] { validate(v, 1e-4, 1086); }), "");
  v.format = VideoFormat::kMp4;  // the ending decides the format
  EXPECT_NE(refusal([&] { validate(v, 1e-4, 10); }), "");
}

}  // namespace
}  // namespace implab
