// The reproducible transcendental functions (reproducible_math.h): the grouped calls (two or
// three arguments in one SIMD call) give bit for bit what the scalar calls give, and the scalar
// calls agree with the C library to SLEEF's stated 3.5 ulp.
#include "implab/reproducible_math.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "test_support.h"

namespace implab {
namespace {

// Same bits, NaN payloads aside (every NaN equals every NaN here).
bool sameBits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

// Distance in units in the last place between two finite doubles of the same sign.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  return std::abs(a - b) /
         (std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b));
}

// Arguments: the IK's own range (coordinates and sines within a metre or so), a wide range of
// magnitudes and both signs, and the special values.
std::vector<double> arguments() {
  std::vector<double> v = {0.0,
                           -0.0,
                           1.0,
                           -1.0,
                           1e-300,
                           -1e-300,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()};
  test::Random rng(7);
  for (int i = 0; i < 20000; ++i) v.push_back(rng.uniform(-1.0, 1.0));
  for (int i = 0; i < 20000; ++i) {
    const double mag = std::pow(10.0, rng.uniform(-30.0, 30.0));
    v.push_back(rng.uniform(0.0, 1.0) < 0.5 ? -mag : mag);
  }
  return v;
}

TEST(ReproducibleMath, ThreeAtan2InOneCallGiveTheScalarBits) {
  const std::vector<double> a = arguments();
  const size_t n = a.size();
  for (size_t i = 0; i < n; ++i) {
    // Three different pairs per call, shifted through the list so that every lane sees each kind.
    const double y[3] = {a[i], a[(i + 7) % n], a[(i + 13) % n]};
    const double x[3] = {a[(i + 3) % n], a[(i + 11) % n], a[(i + 1) % n]};
    double r[3];
    reproducibleAtan2x3(y, x, r);
    for (int k = 0; k < 3; ++k)
      ASSERT_TRUE(sameBits(r[k], reproducibleAtan2(y[k], x[k])))
          << "lane " << k << ": atan2(" << y[k] << ", " << x[k] << ")";
  }
}

// Every pair of the special values (±0, ±inf, NaN, the extremes) in every lane.
TEST(ReproducibleMath, ThreeAtan2InOneCallGiveTheScalarBitsForEverySpecialPair) {
  const std::vector<double> all = arguments();
  const std::vector<double> special(all.begin(), all.begin() + 11);
  for (double y : special)
    for (double x : special)
      for (int lane = 0; lane < 3; ++lane) {
        double ys[3] = {0.5, -0.25, 1.0}, xs[3] = {1.0, 0.75, -2.0}, r[3];
        ys[lane] = y, xs[lane] = x;
        reproducibleAtan2x3(ys, xs, r);
        for (int k = 0; k < 3; ++k)
          ASSERT_TRUE(sameBits(r[k], reproducibleAtan2(ys[k], xs[k])))
              << "lane " << k << ": atan2(" << ys[k] << ", " << xs[k] << ")";
      }
}

TEST(ReproducibleMath, TwoLaneCallsGiveTheScalarBits) {
  const std::vector<double> a = arguments();
  const size_t n = a.size();
  for (size_t i = 0; i < n; ++i) {
    const double y0 = a[i], x0 = a[(i + 5) % n], y1 = a[(i + 9) % n], x1 = a[(i + 2) % n];
    double r0, r1;
    reproducibleAtan2x2(y0, x0, y1, x1, &r0, &r1);
    ASSERT_TRUE(sameBits(r0, reproducibleAtan2(y0, x0)));
    ASSERT_TRUE(sameBits(r1, reproducibleAtan2(y1, x1)));
    if (!(std::abs(y0) < 1e15) || !(std::abs(y1) < 1e15)) continue;  // sincos: SLEEF's range
    double s0, c0, s1, c1, s, c;
    reproducibleSinCos2(y0, y1, &s0, &c0, &s1, &c1);
    reproducibleSinCos(y0, &s, &c);
    ASSERT_TRUE(sameBits(s0, s) && sameBits(c0, c)) << "sincos(" << y0 << ")";
    reproducibleSinCos(y1, &s, &c);
    ASSERT_TRUE(sameBits(s1, s) && sameBits(c1, c)) << "sincos(" << y1 << ")";
  }
}

TEST(ReproducibleMath, Atan2AgreesWithTheCLibraryTo3Point5Ulp) {
  const std::vector<double> a = arguments();
  const size_t n = a.size();
  double worst = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double y = a[i], x = a[(i + 3) % n];
    const double ref = std::atan2(y, x), got = reproducibleAtan2(y, x);
    if (std::isnan(ref)) {
      EXPECT_TRUE(std::isnan(got)) << "atan2(" << y << ", " << x << ")";
      continue;
    }
    if (std::abs(ref) < 1e-300) continue;  // underflowed quotients: both are 0 or subnormal
    ASSERT_EQ(std::signbit(got), std::signbit(ref)) << "atan2(" << y << ", " << x << ")";
    const double e = ulps(got, ref);
    ASSERT_LE(e, 3.5) << "atan2(" << y << ", " << x << ") = " << got << " against " << ref;
    worst = std::max(worst, e);
  }
  RecordProperty("worst_ulps", std::to_string(worst));
}

}  // namespace
}  // namespace implab
