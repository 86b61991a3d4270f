// Stability figures against the formulas, worked by hand for the paper's values.
#include "implab/stability.h"

#include <gtest/gtest.h>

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
