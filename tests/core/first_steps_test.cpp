// The paper's first two control steps against MODEL.md written out here on its own (kinematics,
// IK, dynamics, the computed-torque law and an RK4 step), not through the project's functions:
// at t = 0 the ramp's velocity is already fed forward, so u_0 carries Kv·θ̇d.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "implab/scenario_io.h"
#include "implab/simulator.h"

namespace implab {
namespace {

constexpr double l1 = 0.16, l2 = 0.16, m1 = 1.0, m2 = 1.0, g = 9.81;
constexpr double Kp = 4000.0, Kv = 2000.0, h = 1e-4;

// MODEL.md's experiment: Pd(t) = (0.1 + 0.3/15 t, −0.2/15 t), ṗd = (0.02, −0.2/15), p̈d = 0.
Eigen::Vector2d Pd(double t) { return {0.1 + 0.3 / 15 * t, -0.2 / 15 * t}; }
const Eigen::Vector2d kVd(0.3 / 15, -0.2 / 15);

Eigen::Vector2d ik(const Eigen::Vector2d& p) {
  const double D = (p.squaredNorm() - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  const double t2 = std::atan2(std::sqrt(1 - D * D), D);
  return {std::atan2(p(1), p(0)) - std::atan2(l2 * std::sin(t2), l1 + l2 * std::cos(t2)), t2};
}

Eigen::Matrix2d J(const Eigen::Vector2d& q) {
  const double s1 = std::sin(q(0)), c1 = std::cos(q(0));
  const double s12 = std::sin(q(0) + q(1)), c12 = std::cos(q(0) + q(1));
  Eigen::Matrix2d j;
  j << -l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12;
  return j;
}

Eigen::Matrix2d Jdot(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {  // d/dt of J above
  const double s1 = std::sin(q(0)), c1 = std::cos(q(0));
  const double s12 = std::sin(q(0) + q(1)), c12 = std::cos(q(0) + q(1));
  const double w12 = qd(0) + qd(1);
  Eigen::Matrix2d j;
  j << -l1 * c1 * qd(0) - l2 * c12 * w12, -l2 * c12 * w12, -l1 * s1 * qd(0) - l2 * s12 * w12,
      -l2 * s12 * w12;
  return j;
}

Eigen::Matrix2d M(const Eigen::Vector2d& q) {
  const double c2 = std::cos(q(1));
  Eigen::Matrix2d m;
  m << (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2 * m2 * l1 * l2 * c2, m2 * l2 * l2 + m2 * l1 * l2 * c2,
      m2 * l2 * l2 + m2 * l1 * l2 * c2, m2 * l2 * l2;
  return m;
}

Eigen::Vector2d C(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  const double hh = m2 * l1 * l2 * std::sin(q(1));
  return {-hh * (2 * qd(0) * qd(1) + qd(1) * qd(1)), hh * qd(0) * qd(0)};
}

Eigen::Vector2d G(const Eigen::Vector2d& q) {
  const double c1 = std::cos(q(0)), c12 = std::cos(q(0) + q(1));
  return {(m1 + m2) * g * l1 * c1 + m2 * g * l2 * c12, m2 * g * l2 * c12};
}

// The computed-torque law at time t for the measured (q, qd), with the references from the IK.
Eigen::Vector2d law(double t, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  const Eigen::Vector2d qr = ik(Pd(t));
  const Eigen::Vector2d qdr = J(qr).inverse() * kVd;
  const Eigen::Vector2d qddr = J(qr).inverse() * (Eigen::Vector2d::Zero() - Jdot(qr, qdr) * qdr);
  return M(q) * (qddr + Kv * (qdr - qd) + Kp * (qr - q)) + C(q, qd) + G(q);
}

// One RK4 step of M θ̈ = u − C − G with u held (far from the wall: no contact force).
void rk4(Eigen::Vector2d* q, Eigen::Vector2d* qd, const Eigen::Vector2d& u) {
  auto acc = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) -> Eigen::Vector2d {
    return M(a).inverse() * (u - C(a, b) - G(a));
  };
  const Eigen::Vector2d k1q = *qd, k1v = acc(*q, *qd);
  const Eigen::Vector2d k2q = *qd + 0.5 * h * k1v, k2v = acc(*q + 0.5 * h * k1q, k2q);
  const Eigen::Vector2d k3q = *qd + 0.5 * h * k2v, k3v = acc(*q + 0.5 * h * k2q, k3q);
  const Eigen::Vector2d k4q = *qd + h * k3v, k4v = acc(*q + h * k3q, k4q);
  *q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
  *qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

constexpr double kTorqueTol = 1e-9;  // [N·m], on torques of a few N·m: round-off only
constexpr double kStateTol = 1e-12;  // [rad], [rad/s]

TEST(FirstSteps, TheRampsVelocityIsFedForwardFromTheFirstStep) {
  Simulator sim(builtinScenario("paper"));
  ASSERT_EQ(sim.scenario().sim.step, h);
  Eigen::Vector2d q = ik(Pd(0)), qd = Eigen::Vector2d::Zero();  // MODEL.md's initial state

  // Step 0, t = 0: θ = θd, θ̇ = 0, so u_0 = M (θ̈d + Kv θ̇d) + G with θ̇d = J⁻¹ṗd ≠ 0.
  const Snapshot& s0 = sim.snapshot();
  EXPECT_EQ(s0.t, 0.0);
  EXPECT_TRUE(s0.joints.q.isApprox(q, 1e-14)) << s0.joints.q.transpose() << " vs " << q.transpose();
  const Eigen::Vector2d u0 = law(0.0, q, qd);
  const Eigen::Vector2d qd_ref0 = J(q).inverse() * kVd;
  EXPECT_GT(Kv * qd_ref0.norm(), 100.0);  // the feed-forward is no small part of u_0
  EXPECT_LT((s0.u - u0).norm(), kTorqueTol) << s0.u.transpose() << " vs " << u0.transpose();
  // Without it (the arm starting a step late) u_0 would be G and M θ̈d alone.
  EXPECT_GT((s0.u - G(q)).norm(), 1.0);

  // Step 1, t = h: the plant advanced with u_0 held, then the law at the new state and Pd(h).
  ASSERT_TRUE(sim.step());
  rk4(&q, &qd, u0);
  const Snapshot& s1 = sim.snapshot();
  EXPECT_EQ(s1.t, h);
  EXPECT_LT((s1.joints.q - q).norm(), kStateTol)
      << s1.joints.q.transpose() << " vs " << q.transpose();
  EXPECT_LT((s1.joints.qd - qd).norm(), kStateTol)
      << s1.joints.qd.transpose() << " vs " << qd.transpose();
  // The arm already moves the way Pd does: Ẋ = J θ̇ points along ṗd after one step.
  const Eigen::Vector2d xd1 = J(q) * qd;
  EXPECT_GT(xd1.dot(kVd) / (xd1.norm() * kVd.norm()), 0.999);
  const Eigen::Vector2d u1 = law(h, q, qd);
  EXPECT_LT((s1.u - u1).norm(), kTorqueTol) << s1.u.transpose() << " vs " << u1.transpose();
  EXPECT_TRUE(s1.pd.isApprox(Pd(h), 1e-15));
}

// The start transient as a whole. With the perfect model the joint error z = (e, ė), e = θd − θ,
// obeys MODEL.md's sampled-loop map z_{k+1} = A z_k per joint, from z_0 = (0, θ̇d(0)): the arm
// starts at rest while θd already moves. What the map leaves out is the variation of M⁻¹(u − C −
// G) within a step with u held (|Δθ̈| ≈ |∂G/∂θ| |θ̇| h / |M| ≈ 1e-3 rad/s²), errors of order
// |Δθ̈| / Kp ≈ 3e-7 rad and |Δθ̈| / Kv ≈ 5e-7 rad/s (measured: 8e-8 rad, 4e-7 rad/s). Starting one
// step late would add θ̇d(0) h ≈ 1.5e-5 rad and Kv h θ̇d(0) ≈ 0.03 rad/s.
TEST(FirstSteps, TheStartTransientFollowsTheSampledLoop) {
  Simulator sim(builtinScenario("paper-no-wall"));
  Eigen::Matrix2d A;
  A << 1 - Kp * h * h / 2, h - Kv * h * h / 2, -Kp * h, 1 - Kv * h;
  const Eigen::Vector2d qd_ref0 = J(ik(Pd(0))).inverse() * kVd;
  Eigen::Vector2d z[2] = {{0.0, qd_ref0(0)}, {0.0, qd_ref0(1)}};  // (e, ė) of joints 1 and 2
  double worst_e = 0.0, worst_ed = 0.0, peak_e = 0.0;
  for (int k = 0; k <= 5000; ++k) {  // 0.5 s: the fast pole is gone, the slow one at e^(−1)
    const double t = k * h;
    const Eigen::Vector2d qr = ik(Pd(t)), qdr = J(qr).inverse() * kVd;
    const Snapshot& s = sim.snapshot();
    for (int j = 0; j < 2; ++j) {
      worst_e = std::max(worst_e, std::abs(qr(j) - s.joints.q(j) - z[j](0)));
      worst_ed = std::max(worst_ed, std::abs(qdr(j) - s.joints.qd(j) - z[j](1)));
      peak_e = std::max(peak_e, std::abs(z[j](0)));
      z[j] = A * z[j];
    }
    ASSERT_TRUE(sim.step());
  }
  EXPECT_GT(peak_e, 3e-5);    // the transient itself: about θ̇d(0) / Kv
  EXPECT_LT(worst_e, 1e-6);   // [rad]
  EXPECT_LT(worst_ed, 2e-6);  // [rad/s]
  RecordProperty("worst_e_rad", std::to_string(worst_e));
  RecordProperty("worst_ed_rad_s", std::to_string(worst_ed));
}

}  // namespace
}  // namespace implab
