// Everything outside the arm that pushes on its end effector: the wall, a user's perturbation and
// a measurement's force probe (force_probe.h).
//
// Forces are stated as the force f that the end effector exerts ON its surroundings [N, world
// frame], the convention of the wall and of a wrist force sensor; the joints feel −Jᵀ f.
// Perturbation (the GUI's Ctrl+drag, as MuJoCo's): a spring-damper from the end effector X to an
// anchor A pulls the arm with F = k (A − X) − c Ẋ, so it contributes f = −F.
// Probe: a force F applied on the end effector, held over the step by the simulator; f = −F.
#pragma once

#include <Eigen/Core>

#include "implab/wall.h"

namespace implab {

struct Perturbation {
  bool active = false;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();  // [m]
  double stiffness = 200.0;                          // k [N/m]
  double damping = 5.0;                              // c [N·s/m]
};

struct Environment {
  WallParams wall;
  Eigen::Vector2d wall_normal{-1.0, 0.0};  // wallNormal(wall.normal_deg), kept in step by setWall
  Perturbation perturbation;
  Eigen::Vector2d probe_force = Eigen::Vector2d::Zero();  // F of the force probe, held [N]
  void setWall(const WallParams& w) {
    wall = w;
    wall_normal = wallNormal(w.normal_deg);
  }
};

struct EndEffectorForces {
  WallContact wall;                                        // includes the wall's force
  Eigen::Vector2d perturbation = Eigen::Vector2d::Zero();  // f of the perturbation [N]
  Eigen::Vector2d probe = Eigen::Vector2d::Zero();         // f of the force probe, −F [N]
  Eigen::Vector2d total() const { return wall.force + perturbation + probe; }
};

Eigen::Vector2d perturbationForce(const Perturbation& p, const Eigen::Vector2d& x,
                                  const Eigen::Vector2d& xd);

EndEffectorForces endEffectorForces(const Environment& env, const Eigen::Vector2d& x,
                                    const Eigen::Vector2d& xd);

}  // namespace implab
