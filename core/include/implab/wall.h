// One-sided spring-damper wall (core/MODEL.md, "The wall").
//
// The wall is the half-plane behind its face: a point p_w on the face and the unit normal n that
// points out of the wall, towards the free side. With the end effector at X moving at Ẋ:
//   δ = −n·(X − p_w)        penetration [m]     δ̇ = −n·Ẋ   [m/s]
//   f = −n · max(0, Ke δ + Be δ̇)   if δ > 0, else 0
// f is the force that the end effector exerts ON the wall (world frame) [N]: the wall pushes,
// never pulls, and has no friction. The wall puts the joint torque −Jᵀ f on the arm.
#pragma once

#include <Eigen/Core>

namespace implab {

struct WallParams {
  bool enabled = true;
  double x = 0.2;             // a point on the face, X [m]
  double y = 0.0;             // a point on the face, Y [m]
  double normal_deg = 180.0;  // direction of the outward normal, from +X, CCW [deg]; 180 = faces −X
  double ke = 2000.0;         // stiffness [N/m]
  double be = 0.1;            // damping [N·s/m]
  bool rigid = false;         // Box2D plant only: a rigid Box2D body instead of Ke, Be
};

// Unit outward normal n of the wall. Multiples of 90° are exact (cos 180° is −1, sin 180° is 0,
// not 1.2e-16), so the paper's wall has no spurious Y component.
Eigen::Vector2d wallNormal(double normal_deg);

struct WallContact {
  bool in_contact = false;
  double penetration = 0.0;       // δ [m], may be negative (distance to the face)
  double penetration_rate = 0.0;  // δ̇ [m/s]
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  // f, force of the arm on the wall [N]
};

// The wall's state and force for an end effector at x moving at xd; no contact when disabled.
WallContact wallContact(const WallParams& w, const Eigen::Vector2d& x, const Eigen::Vector2d& xd);
// The same with the unit normal n = wallNormal(w.normal_deg) already at hand.
WallContact wallContact(const WallParams& w, const Eigen::Vector2d& n, const Eigen::Vector2d& x,
                        const Eigen::Vector2d& xd);

}  // namespace implab
