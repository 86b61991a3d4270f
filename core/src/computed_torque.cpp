#include "implab/computed_torque.h"

#include <cmath>
#include <complex>

namespace implab {

double wrapAngle(double a) {
  if (a > -M_PI && a <= M_PI) return a;  // the common case, exact
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

Eigen::Vector2d computedTorque(const ArmParams& arm, const ControlGains& gains, const JointState& s,
                               const JointReference& ref) {
  return computedTorque(arm, gains, s, ArmTrig::of(s.q), ref);
}

Eigen::Vector2d computedTorque(const ArmParams& arm, const ControlGains& gains, const JointState& s,
                               const ArmTrig& t, const JointReference& ref) {
  // In plain doubles, entry by entry in the vector expressions' order (M a + C + G).
  const double e0 = wrapAngle(ref.q(0) - s.q(0)), e1 = wrapAngle(ref.q(1) - s.q(1));
  const double a0 = ref.qdd(0) + gains.kv * (ref.qd(0) - s.qd(0)) + gains.kp * e0;
  const double a1 = ref.qdd(1) + gains.kv * (ref.qd(1) - s.qd(1)) + gains.kp * e1;
  const Eigen::Vector2d ma = times(massEntries(arm, t), {a0, a1});
  const Eigen::Vector2d c = coriolis(arm, t, s.qd), g = gravityTorque(arm, t);
  return {ma(0) + c(0) + g(0), ma(1) + c(1) + g(1)};
}

double innerLoopSpectralRadius(double kp, double kv, double h) {
  return spectralRadius2x2(1.0 - 0.5 * kp * h * h, h - 0.5 * kv * h * h, -kp * h, 1.0 - kv * h);
}

double filterSpectralRadius(double m, double d, double k, double h) {
  return spectralRadius2x2(1.0 - h * h * k / m, h - h * h * d / m, -h * k / m, 1.0 - h * d / m);
}

double spectralRadius2x2(double a11, double a12, double a21, double a22) {
  const double half_trace = 0.5 * (a11 + a22);
  const double det = a11 * a22 - a12 * a21;
  const std::complex<double> root = std::sqrt(std::complex<double>(half_trace * half_trace - det));
  return std::max(std::abs(half_trace + root), std::abs(half_trace - root));
}

}  // namespace implab
