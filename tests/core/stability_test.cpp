// Stability figures against the formulas, worked by hand for the paper's values.
#include "implab/stability.h"

#include <gtest/gtest.h>

#include <complex>
#include <utility>

#include "implab/scenario_io.h"

namespace implab {
namespace {

TEST(Stability, PaperValuesByHand) {
  const StabilityReport r = analyzeStability(builtinScenario("paper"));
  // Free space: √(90/2) = 6.7082 rad/s, ζ = 2 / (2 √(2·90)) = 0.074536.
  EXPECT_NEAR(r.free_space.wn, std::sqrt(45.0), 1e-12);
  EXPECT_NEAR(r.free_space.zeta, 1.0 / std::sqrt(180.0), 1e-12);
  // In contact: √(2090/2) = 32.326 rad/s, ζ = 2.1 / (2 √(2·2090)) = 0.016240.
  EXPECT_NEAR(r.contact.wn, std::sqrt(1045.0), 1e-12);
  EXPECT_NEAR(r.contact.zeta, 2.1 / (2 * std::sqrt(4180.0)), 1e-12);
  // s² + 2000 s + 4000: s = −1000 ± √(10⁶ − 4000).
  EXPECT_NEAR(r.inner_poles[0].real(), -1000 + std::sqrt(996000.0), 1e-9);
  EXPECT_NEAR(r.inner_poles[1].real(), -1000 - std::sqrt(996000.0), 1e-9);
  EXPECT_EQ(r.inner_poles[0].imag(), 0.0);
  EXPECT_NEAR(r.kv_h, 0.2, 1e-15);
  EXPECT_NEAR(r.contact_wn_h, std::sqrt(1045.0) * 1e-4, 1e-15);
  EXPECT_EQ(r.verdict, Verdict::kAmber);
  EXPECT_NE(r.reason.find("in-contact mode very lightly damped"), std::string::npos) << r.reason;
}

TEST(Stability, WellDampedIsGreen) {
  Scenario sc = builtinScenario("paper");
  sc.impedance.dt = Eigen::Vector2d::Constant(2 * std::sqrt(2.0 * 2090.0));  // critical in contact
  const StabilityReport r = analyzeStability(sc);
  EXPECT_NEAR(r.contact.zeta, 1.0 + 0.1 / (2 * std::sqrt(4180.0)), 1e-12);
  EXPECT_EQ(r.verdict, Verdict::kGreen) << r.reason;
}

// The filter's sampled map against a second computation: the eigenvalues of the matrix of one
// step of MODEL.md's semi-implicit Euler, found by iterating the update itself on two unit
// states (the columns of A) and solving the characteristic polynomial here.
double radiusByIteration(double m, double d, double k, double h) {
  auto step = [&](double e, double ed) {
    const double edd = (-d * ed - k * e) / m;
    const double ed1 = ed + h * edd;
    return std::pair{e + h * ed1, ed1};
  };
  const auto [a11, a21] = step(1.0, 0.0);
  const auto [a12, a22] = step(0.0, 1.0);
  const std::complex<double> tr = a11 + a22, det = a11 * a22 - a12 * a21;
  const std::complex<double> disc = std::sqrt(tr * tr - 4.0 * det);
  return std::max(std::abs(0.5 * (tr + disc)), std::abs(0.5 * (tr - disc)));
}

TEST(Stability, FilterRadiusIsTheSampledMapsAndAnOverdampedStepIsRed) {
  // The GUI review's case: Mt = 0.01, Dt = 5000 at h = 1e-4 (Dt·h/Mt = 50): an eigenvalue near
  // 1 − 50 = −49, so the filter diverges, though every ωn·h is small. The panel said "stable".
  Scenario sc = builtinScenario("paper");
  sc.impedance.mt = Eigen::Vector2d::Constant(0.01);
  sc.impedance.dt = Eigen::Vector2d::Constant(5000.0);
  const StabilityReport r = analyzeStability(sc);
  EXPECT_NEAR(r.filter_radius_free, radiusByIteration(0.01, 5000.0, 90.0, 1e-4), 1e-9);
  EXPECT_NEAR(r.filter_radius_contact, radiusByIteration(0.01, 5000.1, 2090.0, 1e-4), 1e-9);
  EXPECT_GT(r.filter_radius_free, 48.0);
  EXPECT_EQ(r.verdict, Verdict::kRed);
  EXPECT_NE(r.reason.find("impedance filter unstable at this step"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("Dt·h/Mt = 50"), std::string::npos) << r.reason;
  // The paper's filter is well inside: both radii below 1, by the same second computation.
  const StabilityReport p = analyzeStability(builtinScenario("paper"));
  EXPECT_NEAR(p.filter_radius_free, radiusByIteration(2.0, 2.0, 90.0, 1e-4), 1e-12);
  EXPECT_LT(p.filter_radius_free, 1.0);
  EXPECT_LT(p.filter_radius_contact, 1.0);
  // Undamped (Dt = 0, the wall off): |λ| = 1 exactly, marginal, not a divergence: not red.
  Scenario undamped = builtinScenario("paper");
  undamped.impedance.dt = Eigen::Vector2d::Zero();
  undamped.wall.enabled = false;
  const StabilityReport u = analyzeStability(undamped);
  EXPECT_NEAR(u.filter_radius_free, 1.0, 1e-12);
  EXPECT_NE(u.verdict, Verdict::kRed) << u.reason;
}

TEST(Stability, TooFastContactModeIsRed) {
  Scenario sc = builtinScenario("paper");
  sc.impedance.mt = Eigen::Vector2d::Constant(1e-3);
  sc.wall.ke = 1e8;  // ωn h = √(1e11) · 1e-4 ≈ 31.6
  const StabilityReport r = analyzeStability(sc);
  EXPECT_EQ(r.verdict, Verdict::kRed);
  EXPECT_GT(r.contact_wn_h, 2.0);
}

TEST(Stability, UsesTheAxisAlongTheWallNormal) {
  Scenario sc = builtinScenario("paper");
  sc.impedance.kt = Eigen::Vector2d(90, 10);
  sc.wall.normal_deg = 90;  // a floor: the Y axis meets it
  EXPECT_NEAR(analyzeStability(sc).free_space.wn, std::sqrt(10 / 2.0), 1e-12);
}

}  // namespace
}  // namespace implab
