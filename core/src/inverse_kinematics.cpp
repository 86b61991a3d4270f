#include "implab/inverse_kinematics.h"

#include <algorithm>
#include <cmath>

#include "implab/reproducible_math.h"

namespace implab {

namespace {
// Moves p radially into the annulus of reach; returns whether it did, and then the unit radial
// direction it moved p along in *radial (left unset otherwise).
IMPLAB_ALWAYS_INLINE bool clampToReach(const ArmParams& arm, Eigen::Vector2d* p,
                                       Eigen::Vector2d* radial) {
  const double r_max = arm.l1 + arm.l2 - kReachMargin;
  const double r_min = std::abs(arm.l1 - arm.l2) + kReachMargin;
  const double r = p->norm();
  if (!(r > r_max) && !(r < r_min)) return false;  // the usual case: no radial direction needed
  *radial = r < 1e-12 ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d(*p / r);
  if (r > r_max) {
    *p = r_max * *radial;
    return true;
  }
  if (r < r_min) {
    *p = r_min * *radial;
    return true;
  }
  return false;
}

// MODEL.md's formulas; the sines and cosines of the result come free from the same triangle:
// with k1 = l1 + l2 c2, k2 = l2 s2 (k1² + k2² = |p|²), θ1 = φ − β where (cos φ, sin φ) = p/|p| and
// (cos β, sin β) = (k1, k2)/|p|, so c1 = (px k1 + py k2)/|p|², s1 = (py k1 − px k2)/|p|².
IMPLAB_ALWAYS_INLINE Eigen::Vector2d ikAngles(const ArmParams& arm, const Eigen::Vector2d& p,
                                              ArmTrig* trig = nullptr) {
  const double r2 = p.squaredNorm();
  double D = (r2 - arm.l1 * arm.l1 - arm.l2 * arm.l2) / (2.0 * arm.l1 * arm.l2);
  D = std::clamp(D, -1.0, 1.0);              // guards round-off at the clamped limits only
  const double s2 = std::sqrt(1.0 - D * D);  // sin θ2 ≥ 0: the elbow branch; cos θ2 = D
  const double k1 = arm.l1 + arm.l2 * D, k2 = arm.l2 * s2;
  double a[3];  // θ2, β and φ: the three atan2 in one call
  reproducibleAtan2x3({s2, k2, p(1)}, {D, k1, p(0)}, a);
  const double q2 = a[0], q1 = a[2] - a[1];
  if (trig)
    *trig = ArmTrig::fromParts((p(1) * k1 - p(0) * k2) / r2, (p(0) * k1 + p(1) * k2) / r2, s2, D);
  return {q1, q2};
}
}  // namespace

Eigen::Vector2d inverseKinematicsPosition(const ArmParams& arm, const Eigen::Vector2d& p,
                                          bool* clamped) {
  Eigen::Vector2d target = p, radial;
  const bool c = clampToReach(arm, &target, &radial);
  if (clamped) *clamped = c;
  return ikAngles(arm, target);
}

JointReference inverseKinematics(const ArmParams& arm, const CartesianSample& target) {
  JointReference ref;
  Eigen::Vector2d p = target.p, v = target.v, a = target.a, radial;
  ref.out_of_reach = clampToReach(arm, &p, &radial);
  if (ref.out_of_reach) {
    v -= radial.dot(v) * radial;
    a -= radial.dot(a) * radial;
  }
  ref.q = ikAngles(arm, p, &ref.trig);
  // J⁻¹ twice and J̇ θ̇d in plain doubles, with solve2's and the products' operations (no 2×2
  // matrix in memory: arm_model.h, jacobianEntries).
  const Entries2x2 J = jacobianEntries(arm, ref.trig);
  const double inv_det = 1.0 / (J.a00 * J.a11 - J.a01 * J.a10);
  ref.qd = solve(J, inv_det, v(0), v(1));
  const Eigen::Vector2d jdq = times(jacobianDotEntries(arm, ref.trig, ref.qd), ref.qd);
  ref.qdd = solve(J, inv_det, a(0) - jdq(0), a(1) - jdq(1));
  return ref;
}

}  // namespace implab
