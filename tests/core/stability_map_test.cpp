// The theory's lines on a sweep map: the zero contour of a known field, and the boundaries of
// the stability figures against their closed forms.
#include "implab/stability_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "implab/scenario_io.h"

namespace implab {
namespace {

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = a + (b - a) * i / (n - 1);
  return v;
}

TEST(StabilityMap, ZeroContourOfACircleLiesOnTheCircle) {
  GridField f;
  f.xs = f.ys = linspace(-2, 2, 41);  // node spacing 0.1
  for (double y : f.ys)
    for (double x : f.xs) f.values.push_back(x * x + y * y - 1.0);
  const auto segs = zeroContour(f);
  ASSERT_GT(segs.size(), 30u);
  // Linear interpolation of r² − 1 along an edge of length 0.1 misplaces the root by at most
  // about spacing² · f'' / (2 |f'|) = 0.01 · 2 / 4 = 0.005.
  for (const auto& s : segs) {
    EXPECT_NEAR(std::hypot(s.x0, s.y0), 1.0, 0.006);
    EXPECT_NEAR(std::hypot(s.x1, s.y1), 1.0, 0.006);
  }
  // Closed: every crossing point is shared by exactly two segments (no loose ends).
  double length = 0.0;
  for (const auto& s : segs) length += std::hypot(s.x1 - s.x0, s.y1 - s.y0);
  EXPECT_NEAR(length, 2.0 * M_PI, 0.02);
}

TEST(StabilityMap, ASaddleCellGivesTwoSeparateLines) {
  GridField f;
  f.xs = f.ys = {0.0, 1.0};
  f.values = {1.0, -1.0, -1.0, 1.0};  // corners: (0,0)+ (1,0)− / (0,1)− (1,1)+: a saddle
  const auto segs = zeroContour(f);
  ASSERT_EQ(segs.size(), 2u);
  // Centre value 0 counts as non-negative, the sign of corner (0,0): the + corners join through
  // the middle and the lines cut off the − corners (1,0) and (0,1).
  for (const auto& s : segs) {
    const double mx = 0.5 * (s.x0 + s.x1), my = 0.5 * (s.y0 + s.y1);
    EXPECT_TRUE((mx > 0.5 && my < 0.5) || (mx < 0.5 && my > 0.5)) << mx << ", " << my;
  }
}

TEST(StabilityMap, ContactDampingLineFollowsItsClosedForm) {
  // ζc = (Dt + Be) / (2 √(Mt (Kt + Ke))) = 1  ⇔  Dt = 2 √(Mt (Kt + Ke)) − Be.
  const Scenario sc = builtinScenario("paper");  // Mt = 2, Be = 0.1, Ke = 2000
  const auto b = theoryBoundaries(sc, "impedance.kt", linspace(10, 1000, 8), "impedance.dt",
                                  linspace(100, 400, 8), false, false);
  ASSERT_EQ(b.size(), 2u);
  ASSERT_FALSE(b[0].segments.empty());
  for (const auto& s : b[0].segments) {
    for (auto [kt, dt] : {std::pair{s.x0, s.y0}, std::pair{s.x1, s.y1}}) {
      const double expect = 2.0 * std::sqrt(2.0 * (kt + 2000.0)) - 0.1;
      EXPECT_NEAR(dt, expect, 1e-3 * expect) << "at Kt = " << kt;
    }
  }
  EXPECT_TRUE(b[1].segments.empty()) << "Kt and Dt do not enter the inner loop";
}

TEST(StabilityMap, InnerLoopLinePassesThroughThePapersLimit) {
  // MODEL.md: with Kp = 4000, Kv = 2000 the sampled inner loop's radius is exactly 1 at h = 1e-3.
  const Scenario sc = builtinScenario("paper");
  const auto b = theoryBoundaries(sc, "control.kv", linspace(1000, 3000, 9), "sim.step",
                                  linspace(2e-4, 2e-3, 9), false, false);
  ASSERT_FALSE(b[1].segments.empty());
  bool found = false;
  for (const auto& s : b[1].segments) {
    if ((s.x0 - 2000.0) * (s.x1 - 2000.0) > 0.0) continue;
    const double u = (2000.0 - s.x0) / (s.x1 - s.x0);
    EXPECT_NEAR(s.y0 + u * (s.y1 - s.y0), 1e-3, 2e-5);
    found = true;
  }
  EXPECT_TRUE(found);
}

TEST(StabilityMap, NoLineWhereTheFigureNeverCrosses) {
  // The paper's Dt = 2 keeps ζc far below 1 over the whole Kt × Ke map.
  const auto b = theoryBoundaries(builtinScenario("paper"), "impedance.kt", {10, 100, 1000},
                                  "wall.ke", {100, 1000, 100000}, true, true);
  EXPECT_TRUE(b[0].segments.empty());
  EXPECT_TRUE(b[1].segments.empty());
}

}  // namespace
}  // namespace implab
