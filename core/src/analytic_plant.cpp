#include "implab/analytic_plant.h"

namespace implab {

namespace {
// θ̈ of one integrator stage, with the stage's contact power fᵀẊ and wall dissipation P_Be [W].
struct Stage {
  Eigen::Vector2d a;
  double contact_power, wall_power;
};

Stage stage(const ArmParams& arm, const ArmTrig& t, const Eigen::Vector2d& qd,
            const Eigen::Vector2d& u, const Environment& env) {
  const Eigen::Matrix2d J = jacobian(arm, t);
  const Eigen::Vector2d xd = J * qd;
  const EndEffectorForces forces = endEffectorForces(env, forwardKinematics(arm, t), xd);
  const Eigen::Vector2d f = forces.total();
  return {solve2(massMatrix(arm, t),
                 u - J.transpose() * f - coriolis(arm, t, qd) - gravityTorque(arm, t)),
          f.dot(xd), wallDissipationPower(env.wall, forces.wall)};
}
}  // namespace

Eigen::Vector2d forwardDynamics(const ArmParams& arm, const ArmTrig& t, const Eigen::Vector2d& qd,
                                const Eigen::Vector2d& u, const Environment& env) {
  return stage(arm, t, qd, u, env).a;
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
  // The work integrals ride along as extra states of the same RK4 (energy.h).
  const Stage k1 = stage(arm_, t0, s0.qd, u, env);
  const Eigen::Vector2d v2 = s0.qd + 0.5 * h * k1.a;
  const Stage k2 = stage(arm_, t0.shifted(0.5 * h * s0.qd), v2, u, env);
  const Eigen::Vector2d v3 = s0.qd + 0.5 * h * k2.a;
  const Stage k3 = stage(arm_, t0.shifted(0.5 * h * v2), v3, u, env);
  const Eigen::Vector2d v4 = s0.qd + h * k3.a;
  const Stage k4 = stage(arm_, t0.shifted(h * v3), v4, u, env);
  s_.q = s0.q + (h / 6.0) * (s0.qd + 2.0 * v2 + 2.0 * v3 + v4);
  s_.qd = s0.qd + (h / 6.0) * (k1.a + 2.0 * k2.a + 2.0 * k3.a + k4.a);
  work_.valid = true;
  work_.contact = (h / 6.0) * (k1.contact_power + 2.0 * k2.contact_power + 2.0 * k3.contact_power +
                               k4.contact_power);
  work_.wall_dissipated =
      (h / 6.0) * (k1.wall_power + 2.0 * k2.wall_power + 2.0 * k3.wall_power + k4.wall_power);
}

}  // namespace implab
