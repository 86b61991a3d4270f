#include "implab/environment.h"

namespace implab {

Eigen::Vector2d perturbationForce(const Perturbation& p, const Eigen::Vector2d& x,
                                  const Eigen::Vector2d& xd) {
  if (!p.active) return Eigen::Vector2d::Zero();
  return -(p.stiffness * (p.anchor - x) - p.damping * xd);
}

EndEffectorForces endEffectorForces(const Environment& env, const Eigen::Vector2d& x,
                                    const Eigen::Vector2d& xd) {
  EndEffectorForces f;
  f.wall = wallContact(env.wall, env.wall_normal, x, xd);
  f.perturbation = perturbationForce(env.perturbation, x, xd);
  f.probe = -env.probe_force;
  return f;
}

}  // namespace implab
