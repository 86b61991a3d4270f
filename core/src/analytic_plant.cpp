#include "implab/analytic_plant.h"

#include <algorithm>
#include <cmath>

namespace implab {

namespace {
// The stage's dynamics in plain doubles, so that they stay in registers (between small Eigen values
// every stage paid stores and reloads): θ̈ from M θ̈ = u − Jᵀ f − C − G at trigonometry t, with the
// stage's Jacobian J, speeds qd, Ẋ = J θ̇ and total force f, its contact power fᵀẊ and wall
// dissipation P_Be. M is arm_model.h's massEntries; C, G and the solve are the formulas of
// arm_model.cpp (coriolis, gravityTorque) and solve2, in their order of operations, so the result
// has their bits. Always inlined into advanceFrom's three stages (and analyticStepStart): the arm's
// parameters and the stage's values stay in registers across the stages, and no StepStart goes
// through memory.
IMPLAB_ALWAYS_INLINE StepStart dynamics(const ArmParams& p, const ArmTrig& t, const Entries2x2& J,
                                        double qd0, double qd1, double xd0, double xd1,
                                        const Eigen::Vector2d& u, double f0, double f1,
                                        double wall_power) {
  const Entries2x2 M = massEntries(p, t);
  const double m00 = M.a00, m01 = M.a01, m11 = M.a11;
  const double h = p.m2 * p.l1 * p.l2 * t.s2;
  const double c0 = -h * (2.0 * qd0 * qd1 + qd1 * qd1), c1 = h * qd0 * qd0;
  const double g2 = p.m2 * p.g * p.l2 * t.c12;
  const double g0 = (p.m1 + p.m2) * p.g * p.l1 * t.c1 + g2;
  const double b0 = u(0) - (J.a00 * f0 + J.a10 * f1) - c0 - g0;
  const double b1 = u(1) - (J.a01 * f0 + J.a11 * f1) - c1 - g2;
  const double inv_det = 1.0 / (m00 * m11 - m01 * m01);
  return {t,
          {(m11 * b0 - m01 * b1) * inv_det, (m00 * b1 - m01 * b0) * inv_det},
          f0 * xd0 + f1 * xd1,
          wall_power};
}

// One integrator stage at trigonometry t, speeds qd and torques u: the Jacobian, Ẋ and the forces
// at the stage, in plain doubles with the formulas of arm_model.cpp (jacobian, forwardKinematics),
// environment.cpp, wall.cpp and energy.cpp (wallDissipationPower) in their order of operations,
// then dynamics().
IMPLAB_ALWAYS_INLINE StepStart stage(const ArmParams& p, const ArmTrig& t,
                                     const Eigen::Vector2d& qdv, const Eigen::Vector2d& u,
                                     const Environment& env) {
  const double qd0 = qdv(0), qd1 = qdv(1);
  const Entries2x2 J = jacobianEntries(p, t);
  const double x0 = p.l1 * t.c1 + p.l2 * t.c12, x1 = p.l1 * t.s1 + p.l2 * t.s12;
  const double xd0 = J.a00 * qd0 + J.a01 * qd1, xd1 = J.a10 * qd0 + J.a11 * qd1;
  // wallContact: f = −n max(0, Ke δ + Be δ̇) while δ > 0.
  const WallParams& w = env.wall;
  double wf0 = 0.0, wf1 = 0.0, wall_power = 0.0;
  if (w.enabled) {
    const double n0 = env.wall_normal(0), n1 = env.wall_normal(1);
    const double pen = -(n0 * (x0 - w.x) + n1 * (x1 - w.y));
    const double rate = -(n0 * xd0 + n1 * xd1);
    if (!(pen <= 0.0)) {
      const double push = std::max(0.0, w.ke * pen + w.be * rate);
      wf0 = -n0 * push, wf1 = -n1 * push;
      wall_power = (std::sqrt(wf0 * wf0 + wf1 * wf1) - w.ke * pen) * rate;
    }
  }
  // EndEffectorForces::total(): the wall's, the perturbation's and the probe's.
  double pf0 = 0.0, pf1 = 0.0;
  const Perturbation& pt = env.perturbation;
  if (pt.active) {
    pf0 = -(pt.stiffness * (pt.anchor(0) - x0) - pt.damping * xd0);
    pf1 = -(pt.stiffness * (pt.anchor(1) - x1) - pt.damping * xd1);
  }
  const double f0 = wf0 + pf0 + -env.probe_force(0), f1 = wf1 + pf1 + -env.probe_force(1);
  return dynamics(p, t, J, qd0, qd1, xd0, xd1, u, f0, f1, wall_power);
}
}  // namespace

StepStart analyticStepStart(const ArmParams& arm, const ArmTrig& t, const Eigen::Vector2d& qd,
                            const Eigen::Vector2d& xd, const Eigen::Vector2d& u,
                            const EndEffectorForces& forces, const WallParams& wall) {
  const Eigen::Vector2d f = forces.total();
  return dynamics(arm, t, jacobianEntries(arm, t), qd(0), qd(1), xd(0), xd(1), u, f(0), f(1),
                  wallDissipationPower(wall, forces.wall));
}

Eigen::Vector2d forwardDynamics(const ArmParams& arm, const ArmTrig& t, const Eigen::Vector2d& qd,
                                const Eigen::Vector2d& u, const Environment& env) {
  return stage(arm, t, qd, u, env).qdd;
}

Eigen::Vector2d forwardDynamics(const ArmParams& arm, const JointState& s, const Eigen::Vector2d& u,
                                const Environment& env) {
  return forwardDynamics(arm, ArmTrig::of(s.q), s.qd, u, env);
}

void AnalyticPlant::advance(const Eigen::Vector2d& u, const Environment& env, double h) {
  advanceFrom(u, env, h, stage(arm_, ArmTrig::of(s_.q), s_.qd, u, env));
}

void AnalyticPlant::advanceFrom(const Eigen::Vector2d& u, const Environment& env, double h,
                                const StepStart& k1) {
  // Classical RK4 on (θ, θ̇). One sincos pair at the step's start (k1.trig); the stages' angles
  // differ from it by h·θ̇-sized increments whose trigonometry follows by angle addition
  // (ArmTrig::shifted). The first stage k1 is the dynamics at the start.
  const JointState s0 = s_;
  const ArmTrig& t0 = k1.trig;
  // The work integrals ride along as extra states of the same RK4 (energy.h).
  const Eigen::Vector2d v2 = s0.qd + 0.5 * h * k1.qdd;
  const StepStart k2 = stage(arm_, t0.shifted(0.5 * h * s0.qd), v2, u, env);
  const Eigen::Vector2d v3 = s0.qd + 0.5 * h * k2.qdd;
  const StepStart k3 = stage(arm_, t0.shifted(0.5 * h * v2), v3, u, env);
  const Eigen::Vector2d v4 = s0.qd + h * k3.qdd;
  const StepStart k4 = stage(arm_, t0.shifted(h * v3), v4, u, env);
  s_.q = s0.q + (h / 6.0) * (s0.qd + 2.0 * v2 + 2.0 * v3 + v4);
  s_.qd = s0.qd + (h / 6.0) * (k1.qdd + 2.0 * k2.qdd + 2.0 * k3.qdd + k4.qdd);
  work_.valid = true;
  work_.contact = (h / 6.0) * (k1.contact_power + 2.0 * k2.contact_power + 2.0 * k3.contact_power +
                               k4.contact_power);
  work_.wall_dissipated =
      (h / 6.0) * (k1.wall_power + 2.0 * k2.wall_power + 2.0 * k3.wall_power + k4.wall_power);
}

}  // namespace implab
