#include "implab/analytic_plant.h"

namespace implab {

Eigen::Vector2d forwardDynamics(const ArmParams& arm, const ArmTrig& t, const Eigen::Vector2d& qd,
                                const Eigen::Vector2d& u, const Environment& env) {
  const Eigen::Matrix2d J = jacobian(arm, t);
  const Eigen::Vector2d f = endEffectorForces(env, forwardKinematics(arm, t), J * qd).total();
  return solve2(massMatrix(arm, t),
                u - J.transpose() * f - coriolis(arm, t, qd) - gravityTorque(arm, t));
}

Eigen::Vector2d forwardDynamics(const ArmParams& arm, const JointState& s, const Eigen::Vector2d& u,
                                const Environment& env) {
  return forwardDynamics(arm, ArmTrig::of(s.q), s.qd, u, env);
}

void AnalyticPlant::advance(const Eigen::Vector2d& u, const Environment& env, double h) {
  // Classical RK4 on (θ, θ̇). One sincos pair at the step's start; the stages' angles differ from
  // it by h·θ̇-sized increments whose trigonometry follows by angle addition (ArmTrig::shifted).
  const JointState s0 = s_;
  const ArmTrig t0 = ArmTrig::of(s0.q);
  const Eigen::Vector2d a1 = forwardDynamics(arm_, t0, s0.qd, u, env);
  const Eigen::Vector2d v2 = s0.qd + 0.5 * h * a1;
  const Eigen::Vector2d a2 = forwardDynamics(arm_, t0.shifted(0.5 * h * s0.qd), v2, u, env);
  const Eigen::Vector2d v3 = s0.qd + 0.5 * h * a2;
  const Eigen::Vector2d a3 = forwardDynamics(arm_, t0.shifted(0.5 * h * v2), v3, u, env);
  const Eigen::Vector2d v4 = s0.qd + h * a3;
  const Eigen::Vector2d a4 = forwardDynamics(arm_, t0.shifted(h * v3), v4, u, env);
  s_.q = s0.q + (h / 6.0) * (s0.qd + 2.0 * v2 + 2.0 * v3 + v4);
  s_.qd = s0.qd + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

}  // namespace implab
