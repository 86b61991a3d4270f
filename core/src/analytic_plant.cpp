#include "implab/analytic_plant.h"

namespace implab {

Eigen::Vector2d forwardDynamics(const ArmParams& arm, const JointState& s, const Eigen::Vector2d& u,
                                const Environment& env) {
  const ArmTrig t = ArmTrig::of(s.q);
  const Eigen::Matrix2d J = jacobian(arm, t);
  const Eigen::Vector2d f =
      endEffectorForces(env, forwardKinematics(arm, t), J * s.qd).total();
  return solve2(massMatrix(arm, t),
                u - J.transpose() * f - coriolis(arm, t, s.qd) - gravityTorque(arm, t));
}

void AnalyticPlant::advance(const Eigen::Vector2d& u, const Environment& env, double h) {
  // Classical RK4 on (θ, θ̇); each stage costs one dynamics evaluation (two sincos).
  const JointState s0 = s_;
  const Eigen::Vector2d a1 = forwardDynamics(arm_, s0, u, env);
  JointState s;
  s.q = s0.q + 0.5 * h * s0.qd;
  s.qd = s0.qd + 0.5 * h * a1;
  const Eigen::Vector2d v2 = s.qd;
  const Eigen::Vector2d a2 = forwardDynamics(arm_, s, u, env);
  s.q = s0.q + 0.5 * h * v2;
  s.qd = s0.qd + 0.5 * h * a2;
  const Eigen::Vector2d v3 = s.qd;
  const Eigen::Vector2d a3 = forwardDynamics(arm_, s, u, env);
  s.q = s0.q + h * v3;
  s.qd = s0.qd + h * a3;
  const Eigen::Vector2d v4 = s.qd;
  const Eigen::Vector2d a4 = forwardDynamics(arm_, s, u, env);
  s_.q = s0.q + (h / 6.0) * (s0.qd + 2.0 * v2 + 2.0 * v3 + v4);
  s_.qd = s0.qd + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

}  // namespace implab
