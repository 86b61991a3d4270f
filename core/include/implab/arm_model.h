// Planar RR arm with point masses at the link ends (core/MODEL.md, "The arm").
//
// Symbols: q = (θ1, θ2) joint angles [rad], θ1 from +X, θ2 relative to link 1, CCW positive;
// qd = dq/dt [rad/s]; X = end-effector position in the world frame [m], Y up, base at origin.
//
//   X = l1 c1 + l2 c12,  Y = l1 s1 + l2 s12
//   M(q) qdd + C(q, qd) + G(q) = u − Jᵀ(q) f
//   M11 = (m1+m2) l1² + m2 l2² + 2 m2 l1 l2 c2,  M12 = M21 = m2 l2² + m2 l1 l2 c2,  M22 = m2 l2²
//   h = m2 l1 l2 s2,  C1 = −h (2 qd1 qd2 + qd2²),  C2 = h qd1²
//   G1 = (m1+m2) g l1 c1 + m2 g l2 c12,  G2 = m2 g l2 c12
#pragma once

#include <Eigen/Core>

namespace implab {

struct ArmParams {
  double l1 = 0.16;  // link 1 length [m]
  double l2 = 0.16;  // link 2 length [m]
  double m1 = 1.0;   // point mass at the end of link 1 [kg]
  double m2 = 1.0;   // point mass at the end of link 2 (the end effector) [kg]
  double g = 9.81;   // gravity magnitude, acting along −Y [m/s²]
};

// Joint-space state of the arm.
struct JointState {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();   // [rad]
  Eigen::Vector2d qd = Eigen::Vector2d::Zero();  // [rad/s]
};

// The trigonometry of one configuration, computed once (two sincos, angle addition for θ1+θ2)
// and shared by every quantity below, so a dynamics evaluation costs two sincos in all.
struct ArmTrig {
  double s1, c1, s2, c2, s12, c12;
  static ArmTrig of(const Eigen::Vector2d& q);
  // From the sines and cosines of θ1 and θ2 (e.g. found algebraically by the IK).
  static ArmTrig fromParts(double s1, double c1, double s2, double c2) {
    return {s1, c1, s2, c2, s1 * c2 + c1 * s2, c1 * c2 - s1 * s2};
  }
  // The trigonometry of q + dq, by angle addition from this one: for the small increments of an
  // integrator stage (|dq| < 0.01 rad) sin and cos of dq come from their Taylor series, exact to
  // round-off, so a stage costs no sincos at all; larger increments fall back to sincos. Inline:
  // it is part of every integrator stage.
  ArmTrig shifted(const Eigen::Vector2d& dq) const;
};

namespace detail {
void sinCosOf(double d, double* s, double* c);  // reproducibleSinCos
// sin and cos of a small angle: for |d| < 0.01 the first omitted Taylor terms are below 1e-24.
// Products with the reciprocals, not divisions (a division costs several multiplications); the
// batch engine's lanes (core/src/batch/lane_kernel.cpp) evaluate the same expressions.
inline void smallSinCos(double d, double* s, double* c) {
  if (d < 1e-2 && d > -1e-2) {  // |d| < 0.01
    const double d2 = d * d;
    *s = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
    *c =
        1.0 - d2 * 0.5 *
                  (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
  } else {
    sinCosOf(d, s, c);
  }
}
}  // namespace detail

#if defined(__GNUC__)
#define IMPLAB_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define IMPLAB_ALWAYS_INLINE inline
#endif

// Always inlined: called out of line it returned its six values through memory, which cost the
// Simulator's step about 4 %.
IMPLAB_ALWAYS_INLINE ArmTrig ArmTrig::shifted(const Eigen::Vector2d& dq) const {
  double sd1, cd1, sd2, cd2;
  detail::smallSinCos(dq(0), &sd1, &cd1);
  detail::smallSinCos(dq(1), &sd2, &cd2);
  return fromParts(s1 * cd1 + c1 * sd1, c1 * cd1 - s1 * sd1, s2 * cd2 + c2 * sd2,
                   c2 * cd2 - s2 * sd2);
}

Eigen::Vector2d forwardKinematics(const ArmParams& p, const ArmTrig& t);  // X [m]
Eigen::Vector2d elbowPosition(const ArmParams& p, const ArmTrig& t);      // link-1 tip [m]
Eigen::Matrix2d jacobian(const ArmParams& p, const ArmTrig& t);           // dX/dq [m/rad]
Eigen::Matrix2d jacobianDot(const ArmParams& p, const ArmTrig& t,         // dJ/dt [m/(rad·s)]
                            const Eigen::Vector2d& qd);
Eigen::Matrix2d massMatrix(const ArmParams& p, const ArmTrig& t);  // M(q) [kg·m²]
Eigen::Vector2d coriolis(const ArmParams& p, const ArmTrig& t,     // C(q, qd) [N·m]
                         const Eigen::Vector2d& qd);
Eigen::Vector2d gravityTorque(const ArmParams& p, const ArmTrig& t);  // G(q) [N·m]

// The entries of J(θ), J̇(θ, θ̇) and M(θ) in plain doubles, the one place of their formulas
// (jacobian(), jacobianDot() and massMatrix() build their matrices from these). The step uses them
// directly: a 2×2 Eigen matrix built with scalar stores and read back by columns as pairs stalls
// store forwarding on the step's critical path.
struct Entries2x2 {
  double a00, a01, a10, a11;
};
IMPLAB_ALWAYS_INLINE Entries2x2 jacobianEntries(const ArmParams& p, const ArmTrig& t) {
  return {-p.l1 * t.s1 - p.l2 * t.s12, -p.l2 * t.s12, p.l1 * t.c1 + p.l2 * t.c12, p.l2 * t.c12};
}
IMPLAB_ALWAYS_INLINE Entries2x2 massEntries(const ArmParams& p, const ArmTrig& t) {
  const double m2l2l2 = p.m2 * p.l2 * p.l2;
  const double m2l1l2c2 = p.m2 * p.l1 * p.l2 * t.c2;
  const double m01 = m2l2l2 + m2l1l2c2;
  return {(p.m1 + p.m2) * p.l1 * p.l1 + m2l2l2 + 2.0 * m2l1l2c2, m01, m01, m2l2l2};
}
IMPLAB_ALWAYS_INLINE Entries2x2 jacobianDotEntries(const ArmParams& p, const ArmTrig& t,
                                                   const Eigen::Vector2d& qd) {
  const double w1 = qd(0), w12 = qd(0) + qd(1);
  return {-p.l1 * t.c1 * w1 - p.l2 * t.c12 * w12, -p.l2 * t.c12 * w12,
          -p.l1 * t.s1 * w1 - p.l2 * t.s12 * w12, -p.l2 * t.s12 * w12};
}
// A v, each entry the sum of two products as in Eigen's product: the product's bits.
IMPLAB_ALWAYS_INLINE Eigen::Vector2d times(const Entries2x2& a, const Eigen::Vector2d& v) {
  const double v0 = v(0), v1 = v(1);
  return {a.a00 * v0 + a.a01 * v1, a.a10 * v0 + a.a11 * v1};
}
// A⁻¹ b by solve2's formula.
IMPLAB_ALWAYS_INLINE Eigen::Vector2d solve(const Entries2x2& a, double inv_det, double b0,
                                           double b1) {
  return {(a.a11 * b0 - a.a01 * b1) * inv_det, (a.a00 * b1 - a.a10 * b0) * inv_det};
}

// Convenience overloads taking angles.
Eigen::Vector2d forwardKinematics(const ArmParams& p, const Eigen::Vector2d& q);
Eigen::Matrix2d jacobian(const ArmParams& p, const Eigen::Vector2d& q);
Eigen::Matrix2d massMatrix(const ArmParams& p, const Eigen::Vector2d& q);

// ½ qdᵀ M qd [J] and m1 g y1 + m2 g y2 [J] (zero at Y = 0).
double kineticEnergy(const ArmParams& p, const ArmTrig& t, const Eigen::Vector2d& qd);
double potentialEnergy(const ArmParams& p, const ArmTrig& t);

// Closed-form inverse of a 2×2 matrix (M and J are 2×2; a general solver is wasted work here).
// The caller guarantees det ≠ 0 (M is SPD; J is regular away from the reach limits).
inline Eigen::Vector2d solve2(const Eigen::Matrix2d& A, const Eigen::Vector2d& b) {
  const double inv_det = 1.0 / (A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0));  // one division, not two
  return {(A(1, 1) * b(0) - A(0, 1) * b(1)) * inv_det, (A(0, 0) * b(1) - A(1, 0) * b(0)) * inv_det};
}

}  // namespace implab
