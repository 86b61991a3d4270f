// Video frames: the size and pixel layout ffmpeg is told; the same drawing at a larger size (1080p
// is 720p scaled up); the wall where the scenario puts it at a small size; the plots growing.
#include "frame_renderer.h"

#include <gtest/gtest.h>

#include <QChart>
#include <QChartView>
#include <QImage>
#include <cmath>

#include "implab/scenario_io.h"
#include "implab/simulator.h"
#include "plot_panel.h"

namespace implab::ui {
namespace {

// Runs the paper's scenario to time t, feeding every step to the renderer.
void runTo(FrameRenderer& r, Simulator& sim, double t) {
  while (sim.snapshot().t < t - 1e-9) {
    sim.step();
    r.add(sim.snapshot());
  }
}

QImage frameAt(QSize size, VideoLayout layout, double t) {
  const Scenario sc = builtinScenario("paper");
  FrameRenderer r(sc, size, layout, 0.0, sc.sim.duration);
  Simulator sim(sc);
  r.add(sim.snapshot());
  runTo(r, sim, t);
  QImage f = r.render().copy();
  if (qEnvironmentVariableIsSet("IMPLAB_DUMP"))
    f.save(QStringLiteral("/tmp/vt/dump-%1x%2-%3-%4.png")
               .arg(size.width())
               .arg(size.height())
               .arg(int(layout))
               .arg(t));
  return f;
}

// Mean absolute difference per channel, 0..255.
double meanDifference(const QImage& a, const QImage& b) {
  double sum = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      sum += std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) +
             std::abs(qBlue(p) - qBlue(q));
    }
  return sum / (3.0 * a.width() * a.height());
}

// Pixels within `tol` of a colour, in a rectangle.
int countNear(const QImage& img, QRect r, QColor c, int tol = 40) {
  int n = 0;
  for (int y = r.top(); y <= r.bottom(); ++y)
    for (int x = r.left(); x <= r.right(); ++x) {
      const QRgb p = img.pixel(x, y);
      if (std::abs(qRed(p) - c.red()) + std::abs(qGreen(p) - c.green()) +
              std::abs(qBlue(p) - c.blue()) <
          tol)
        ++n;
    }
  return n;
}

TEST(FrameRenderer, FramesHaveTheSizeAndFormatAsked) {
  const QImage f = frameAt({320, 240}, VideoLayout::kScenePlots, 0.1);
  EXPECT_EQ(f.size(), QSize(320, 240));
  EXPECT_EQ(f.format(), QImage::Format_RGB32);
  EXPECT_EQ(f.bytesPerLine(), 320 * 4);  // rows without padding, as ffmpeg reads them
}

TEST(FrameRenderer, ALargeFrameIsTheDesignSizeScaledUp) {
  // 1080p is the 720p layout drawn 1.5 times larger, not a different layout.
  const QImage big = frameAt({1920, 1080}, VideoLayout::kScenePlots, 5.3);
  const QImage design = frameAt({1280, 720}, VideoLayout::kScenePlots, 5.3);
  const QImage scaled = big.scaled(1280, 720, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
  const QImage other = frameAt({1280, 720}, VideoLayout::kScene, 5.3);  // a different drawing
  const double same = meanDifference(scaled, design), different = meanDifference(scaled, other);
  // Text and thin lines are rasterised differently at each size; the drawing must coincide.
  EXPECT_LT(same, 0.25 * different) << "same " << same << ", different layout " << different;
}

TEST(FrameRenderer, ASmallFrameShowsTheWallRightOfTheArm) {
  // 640x360 is drawn below the design size (the painter scales down). The wall's hatching fills
  // the scene right of the face at X = 0.2 m, and none of it is left of the arm's base.
  const QImage f = frameAt({640, 360}, VideoLayout::kScene, 0.2);
  const QColor hatch("#7f8c8d");
  const int right = countNear(f, QRect(560, 150, 80, 150), hatch);
  const int left = countNear(f, QRect(30, 150, 80, 150), hatch);
  EXPECT_GT(right, 100) << right;
  EXPECT_EQ(left, 0);
}

TEST(FrameRenderer, ThePlotsGrowAcrossTheVideosTimeAxis) {
  // The X chart's curve (Xr, orange, drawn on top) ends further right as time goes on: the time
  // axis spans the whole run, 15 s, over some 600 px, so 2 s more is some 80 px more.
  const QColor modified("#d35400");
  auto rightEnd = [&](double t) {
    const QImage f = frameAt({1280, 720}, VideoLayout::kScenePlots, t);
    const QRect x_chart(640, 110, 639, 120);  // below the legend, above the axis labels
    int right = -1;
    for (int x = x_chart.left(); x <= x_chart.right(); ++x)
      if (countNear(f, QRect(x, x_chart.top(), 1, x_chart.height()), modified) > 0) right = x;
    return right;
  };
  const int at2 = rightEnd(2.0), at4 = rightEnd(4.0);
  EXPECT_GT(at2, 640);
  EXPECT_GT(at4 - at2, 50) << at2 << " → " << at4;
  EXPECT_LT(at4 - at2, 120) << at2 << " → " << at4;
}

// A frame's stacked charts share one time axis, as in the window (alignPlotAreas): a video is
// drawn with no event loop, where the alignment's queued step never came and the plot areas
// started some 10 px apart.
TEST(FrameRenderer, TheStackedChartsTimeAxesLineUp) {
  const Scenario sc = builtinScenario("paper");
  FrameRenderer r(sc, {1280, 720}, VideoLayout::kScenePlots, 0.0, sc.sim.duration);
  Simulator sim(sc);
  r.add(sim.snapshot());
  runTo(r, sim, 6.0);  // in contact: the force axis's labels ("0", "2") differ from X's ("0.20")
  r.render();
  ASSERT_NE(r.plotPanel(), nullptr);
  const QList<QChartView*> views = r.plotPanel()->views();
  ASSERT_EQ(views.size(), 3);
  for (QChartView* v : views)
    EXPECT_NEAR(v->chart()->plotArea().left(), views[0]->chart()->plotArea().left(), 1.0)
        << v->chart()->title().toStdString();
}

}  // namespace
}  // namespace implab::ui
