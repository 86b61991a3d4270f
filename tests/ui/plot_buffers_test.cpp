// The live plots' buffers and decimation (plot_buffers.h), against brute force: times on a grid of
// 1/1024 s and bucket widths that are powers of two, so that each point's bucket is exactly
// floor((t − t0) / width) and can be worked out independently of the code under test.
#include "plot_buffers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

namespace implab::ui {
namespace {

struct Pt {
  double t;
  float v;
};

const auto ptTime = [](const Pt& p) { return p.t; };
const auto ptValue = [](const Pt& p) { return p.v; };

std::vector<Pt> randomPoints(unsigned seed, int n) {
  std::mt19937 rng(seed);  // the values need not be portable, only varied
  std::uniform_real_distribution<float> v(-5.0f, 5.0f);
  std::vector<Pt> pts;
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    t += double(1 + rng() % 7) / 1024.0;  // gaps of 1 to 7 ticks: empty buckets too
    pts.push_back({t, v(rng)});
  }
  return pts;
}

TEST(PlotBuffers, EachBucketGivesItsMinimumAndMaximumAsSamplesInTimeOrder) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const std::vector<Pt> pts = randomPoints(seed, 2000);
    const double t0 = 0.25, width = 1.0 / 64.0;  // 16 ticks a bucket
    const auto first =
        std::lower_bound(pts.begin(), pts.end(), t0, [](const Pt& p, double t) { return p.t < t; });
    QList<QPointF> out;
    double lo = 1e300, hi = -1e300;
    int buckets = 0;
    forEachBucket(first, pts.end(), t0, width, ptTime, [&](auto b, auto e) {
      ++buckets;
      appendMinMax(b, e, ptTime, ptValue, &out, &lo, &hi);
      return true;
    });
    // Brute force: each point's bucket index, and per index the first minimum and first maximum.
    std::map<long, std::pair<const Pt*, const Pt*>> want;  // index → (min, max)
    for (const Pt& p : pts) {
      if (p.t < t0) continue;
      const long k = long(std::floor((p.t - t0) / width));
      auto [it, fresh] = want.try_emplace(k, &p, &p);
      if (fresh) continue;
      if (p.v < it->second.first->v) it->second.first = &p;
      if (p.v > it->second.second->v) it->second.second = &p;
    }
    std::vector<QPointF> expected;
    double want_lo = 1e300, want_hi = -1e300;
    for (const auto& [k, mm] : want) {
      const Pt* a = mm.first->t <= mm.second->t ? mm.first : mm.second;
      const Pt* b = a == mm.first ? mm.second : mm.first;
      expected.emplace_back(a->t, double(a->v));
      if (a != b) expected.emplace_back(b->t, double(b->v));
      want_lo = std::min(want_lo, double(mm.first->v));
      want_hi = std::max(want_hi, double(mm.second->v));
    }
    EXPECT_EQ(buckets, int(want.size())) << "seed " << seed;
    ASSERT_EQ(out.size(), qsizetype(expected.size())) << "seed " << seed;
    for (size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(out[qsizetype(i)].x(), expected[i].x()) << "seed " << seed << ", point " << i;
      EXPECT_EQ(out[qsizetype(i)].y(), expected[i].y()) << "seed " << seed << ", point " << i;
    }
    EXPECT_EQ(lo, want_lo);
    EXPECT_EQ(hi, want_hi);
  }
}

TEST(PlotBuffers, ABucketHoldsAtLeastOnePointAndTheCallerCanStop) {
  // Three points in one bucket, then one per bucket; stop at the first bucket starting past 1 s.
  const std::vector<Pt> pts = {{0.0, 1}, {0.25, 3}, {0.5, 2}, {1.0, 4}, {2.0, 5}, {3.0, 6}};
  std::vector<std::pair<double, double>> seen;  // (first time, last time) of each bucket
  forEachBucket(pts.begin(), pts.end(), 0.0, 1.0, ptTime, [&](auto b, auto e) {
    if (b->t > 1.0) return false;
    seen.emplace_back(b->t, std::prev(e)->t);
    return true;
  });
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], std::make_pair(0.0, 0.5));
  EXPECT_EQ(seen[1], std::make_pair(1.0, 1.0));
}

TEST(PlotBuffers, RecentKeepsItsSecondsAndTheWholeRunThinsByHalves) {
  PlotBuffers<Pt> b;
  for (int i = 0; i <= 4000; ++i) b.push({i / 1000.0, float(i)});  // 4 s at 1 kHz
  b.bound(1.0, 100);
  // The last second at full rate: 3.000 … 4.000 s.
  EXPECT_EQ(b.recent.size(), 1001u);
  EXPECT_EQ(b.recent.front().t, 3.0);
  // One point every 0.01 s (401), over 100: every other one kept (201), sampled every 0.02 s.
  EXPECT_EQ(b.whole.size(), 201u);
  EXPECT_DOUBLE_EQ(b.whole_period, 0.02);
  for (size_t i = 0; i < b.whole.size(); ++i) EXPECT_NEAR(b.whole[i].t, 0.02 * double(i), 1e-12);
  b.push({4.01, 0});  // less than 0.02 s after the last whole-run point (4.00): recent only
  b.push({4.02, 0});
  EXPECT_EQ(b.whole.back().t, 4.02);
  EXPECT_EQ(b.whole[b.whole.size() - 2].t, 4.0);
  b.clearRun();
  EXPECT_TRUE(b.recent.empty() && b.whole.empty());
  EXPECT_EQ(b.whole_period, 0.01);
}

// With a Peak, the whole run keeps each period's lowest and highest value, through thinnings too:
// one-sample spikes up and down between periods' first samples are still in it, and a value that
// rises at every sample does not stretch a period (each keeps two samples, 10 ms apart).
struct PtPeak {
  float operator()(const Pt& p) const { return p.v; }
};

TEST(PlotBuffers, AWholeRunWithAPeakKeepsEachPeriodsExtremes) {
  PlotBuffers<Pt, PtPeak> b;
  // 4 s at 1 kHz of v = 1, a spike to 50 at 1.2345 s and one down to −7 at 2.5675 s.
  auto value = [](int i) { return i == 1234 ? 50.0f : i == 2567 ? -7.0f : 1.0f; };
  for (int i = 0; i <= 4000; ++i) b.push({i / 1000.0, value(i)});
  ASSERT_EQ(b.whole.size(), 2u * 401u);  // 401 periods of 10 ms, two samples each
  auto has = [&](double t, float v) {
    for (const Pt& p : b.whole)
      if (std::abs(p.t - t) < 1e-12 && p.v == v) return true;
    return false;
  };
  EXPECT_TRUE(has(1.234, 50.0f));
  EXPECT_TRUE(has(2.567, -7.0f));
  for (size_t i = 1; i < b.whole.size(); ++i) EXPECT_LE(b.whole[i - 1].t, b.whole[i].t) << i;
  b.bound(1.0, 500);  // thinned once: periods of 20 ms, two samples each
  EXPECT_DOUBLE_EQ(b.whole_period, 0.02);
  EXPECT_EQ(b.whole.size(), 2u * 201u);
  EXPECT_TRUE(has(1.234, 50.0f));
  EXPECT_TRUE(has(2.567, -7.0f));

  PlotBuffers<Pt, PtPeak> rising;
  for (int i = 0; i <= 1000; ++i) rising.push({i / 1000.0, float(i)});
  ASSERT_EQ(rising.whole.size(), 2u * 101u);
  for (size_t i = 0; i + 1 < rising.whole.size(); i += 2) {
    EXPECT_NEAR(rising.whole[i].t, 0.005 * double(i), 1e-12);  // the period's first sample
    EXPECT_EQ(rising.whole[i].v, float(5 * i));                // its lowest
  }
}

TEST(PlotBuffers, ABranchMovesTheFutureToThePreviousBranchAndKeepsItWhenNothingFollows) {
  PlotBuffers<Pt> b;
  for (int i = 0; i <= 100; ++i) b.push({i / 100.0, float(i)});
  ASSERT_TRUE(b.branchAt(0.5));
  EXPECT_EQ(b.recent.back().t, 0.5);
  EXPECT_EQ(b.whole.back().t, 0.5);
  ASSERT_EQ(b.previous.size(), 50u);  // 0.51 … 1.00
  EXPECT_EQ(b.previous.front().t, 0.51);
  EXPECT_EQ(b.previous.back().t, 1.0);
  // Branching again at the end of the data abandons nothing: the previous branch stays.
  EXPECT_FALSE(b.branchAt(0.5));
  EXPECT_EQ(b.previous.size(), 50u);
}

TEST(PlotBuffers, TheShownSpanFollowsTheDataOrTheCursor) {
  std::deque<Pt> pts;
  for (int i = 0; i <= 3000; ++i) pts.push_back({i / 100.0, 0});  // 0 … 30 s
  EXPECT_EQ(shownSpan(pts, false, 10.0, std::nullopt), std::make_pair(20.0, 30.0));
  EXPECT_EQ(shownSpan(pts, true, 10.0, std::nullopt), std::make_pair(0.0, 30.0));
  // A cursor within the last 90% of the window leaves it; one further back centres it.
  EXPECT_EQ(shownSpan(pts, false, 10.0, 22.0), std::make_pair(20.0, 30.0));
  EXPECT_EQ(shownSpan(pts, false, 10.0, 12.0), std::make_pair(7.0, 17.0));
  EXPECT_EQ(shownSpan(pts, false, 10.0, 1.0), std::make_pair(0.0, 10.0));
}

}  // namespace
}  // namespace implab::ui
