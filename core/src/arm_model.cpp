#include "implab/arm_model.h"

#include <cmath>

#include "implab/reproducible_math.h"

namespace implab {

ArmTrig ArmTrig::of(const Eigen::Vector2d& q) {
  ArmTrig t{};
  reproducibleSinCos2(q(0), q(1), &t.s1, &t.c1, &t.s2, &t.c2);
  // Angle addition instead of a third sincos: the step's cost is dominated by trigonometry.
  t.s12 = t.s1 * t.c2 + t.c1 * t.s2;
  t.c12 = t.c1 * t.c2 - t.s1 * t.s2;
  return t;
}

namespace detail {
void sinCosOf(double d, double* s, double* c) { reproducibleSinCos(d, s, c); }
}  // namespace detail

Eigen::Vector2d forwardKinematics(const ArmParams& p, const ArmTrig& t) {
  return {p.l1 * t.c1 + p.l2 * t.c12, p.l1 * t.s1 + p.l2 * t.s12};
}

Eigen::Vector2d elbowPosition(const ArmParams& p, const ArmTrig& t) {
  return {p.l1 * t.c1, p.l1 * t.s1};
}

Eigen::Matrix2d jacobian(const ArmParams& p, const ArmTrig& t) {
  const Entries2x2 j = jacobianEntries(p, t);
  Eigen::Matrix2d J;
  J << j.a00, j.a01, j.a10, j.a11;
  return J;
}

Eigen::Matrix2d jacobianDot(const ArmParams& p, const ArmTrig& t, const Eigen::Vector2d& qd) {
  const Entries2x2 j = jacobianDotEntries(p, t, qd);
  Eigen::Matrix2d Jd;
  Jd << j.a00, j.a01, j.a10, j.a11;
  return Jd;
}

Eigen::Matrix2d massMatrix(const ArmParams& p, const ArmTrig& t) {
  const Entries2x2 m = massEntries(p, t);
  Eigen::Matrix2d M;
  M << m.a00, m.a01, m.a10, m.a11;
  return M;
}

Eigen::Vector2d coriolis(const ArmParams& p, const ArmTrig& t, const Eigen::Vector2d& qd) {
  const double h = p.m2 * p.l1 * p.l2 * t.s2;
  return {-h * (2.0 * qd(0) * qd(1) + qd(1) * qd(1)), h * qd(0) * qd(0)};
}

Eigen::Vector2d gravityTorque(const ArmParams& p, const ArmTrig& t) {
  const double g2 = p.m2 * p.g * p.l2 * t.c12;
  return {(p.m1 + p.m2) * p.g * p.l1 * t.c1 + g2, g2};
}

Eigen::Vector2d forwardKinematics(const ArmParams& p, const Eigen::Vector2d& q) {
  return forwardKinematics(p, ArmTrig::of(q));
}
Eigen::Matrix2d jacobian(const ArmParams& p, const Eigen::Vector2d& q) {
  return jacobian(p, ArmTrig::of(q));
}
Eigen::Matrix2d massMatrix(const ArmParams& p, const Eigen::Vector2d& q) {
  return massMatrix(p, ArmTrig::of(q));
}

double kineticEnergy(const ArmParams& p, const ArmTrig& t, const Eigen::Vector2d& qd) {
  const Eigen::Vector2d mq = times(massEntries(p, t), qd);
  return 0.5 * (qd(0) * mq(0) + qd(1) * mq(1));
}

double potentialEnergy(const ArmParams& p, const ArmTrig& t) {
  const double y1 = p.l1 * t.s1;
  const double y2 = y1 + p.l2 * t.s12;
  return p.m1 * p.g * y1 + p.m2 * p.g * y2;
}

}  // namespace implab
