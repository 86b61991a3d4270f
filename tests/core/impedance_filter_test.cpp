// The admittance filter against the closed-form response of Mt ë + Dt ė + Kt e = F.
#include "implab/impedance_filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace implab {
namespace {

// Closed-form step response from rest (underdamped): e(t) = F/Kt [1 − e^{−ζωt}(cos ωd t +
// ζω/ωd sin ωd t)].
double stepResponse(double m, double d, double k, double F, double t) {
  const double wn = std::sqrt(k / m), zeta = d / (2 * std::sqrt(m * k));
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  return F / k *
         (1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t)));
}

double worstStepError(double h, double t_end) {
  ImpedanceParams p;  // the paper's Mt = 2, Dt = 2, Kt = 90: ζ ≈ 0.075, lightly damped
  const Eigen::Vector2d F(3.0, -1.5);
  ImpedanceState s;
  double worst = 0.0;
  const long n = std::lround(t_end / h);
  for (long k = 0; k < n; ++k) {
    s = impedanceAdvance(s, impedanceAccel(p, s, F), h);
    const double t = (k + 1) * h;
    worst = std::max(worst, std::abs(s.e(0) - stepResponse(2, 2, 90, 3.0, t)));
    worst = std::max(worst, std::abs(s.e(1) - stepResponse(2, 2, 90, -1.5, t)) * 2);
  }
  return worst;
}

TEST(ImpedanceFilter, StepResponseMatchesClosedForm) {
  const double scale = 3.0 / 90.0;  // F/Kt
  EXPECT_LT(worstStepError(1e-4, 5.0), 2e-3 * scale);
}

// Semi-implicit Euler is first order: ten times smaller step, about ten times smaller error.
TEST(ImpedanceFilter, ErrorShrinksInProportionToTheStep) {
  const double ratio = worstStepError(1e-3, 5.0) / worstStepError(1e-4, 5.0);
  EXPECT_GT(ratio, 7.0);
  EXPECT_LT(ratio, 13.0);
}

TEST(ImpedanceFilter, SteadyStateIsForceOverStiffness) {
  ImpedanceParams p;
  p.kt = Eigen::Vector2d(90.0, 40.0);
  p.dt = Eigen::Vector2d(30.0, 30.0);  // well damped, to settle quickly
  const Eigen::Vector2d F(1.8, -0.4);
  ImpedanceState s;
  for (int k = 0; k < 200000; ++k) s = impedanceAdvance(s, impedanceAccel(p, s, F), 1e-4);
  EXPECT_NEAR(s.e(0), 1.8 / 90.0, 1e-9);
  EXPECT_NEAR(s.e(1), -0.4 / 40.0, 1e-9);
}

TEST(ImpedanceFilter, DisabledFilterDoesNotMove) {
  ImpedanceParams p;
  p.enabled = false;
  EXPECT_EQ(impedanceAccel(p, ImpedanceState{}, Eigen::Vector2d(5, 5)), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace implab
