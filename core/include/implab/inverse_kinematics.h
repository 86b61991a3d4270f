// Geometric inverse kinematics, elbow branch θ2 ≥ 0, with the reach clamp of core/MODEL.md.
//
//   D = (px² + py² − l1² − l2²) / (2 l1 l2),  θ2 = atan2(+√(1 − D²), D)
//   θ1 = atan2(py, px) − atan2(l2 sin θ2, l1 + l2 cos θ2)
//   q̇d = J⁻¹ ṗ,  q̈d = J⁻¹ (p̈ − J̇ q̇d),  J and J̇ at the IK angles (not the measured ones).
// A target beyond |p| > l1 + l2 − ε or inside |p| < |l1 − l2| + ε (ε = 1e-4 m) is moved radially
// onto that limit and the radial parts of ṗ and p̈ are dropped; at |p| < 1e-12 the radial direction
// is +X.
#pragma once

#include "implab/arm_model.h"
#include "implab/trajectory.h"

namespace implab {

constexpr double kReachMargin = 1e-4;  // ε [m]

struct JointReference {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();    // θd [rad]
  Eigen::Vector2d qd = Eigen::Vector2d::Zero();   // θ̇d [rad/s]
  Eigen::Vector2d qdd = Eigen::Vector2d::Zero();  // θ̈d [rad/s²]
  bool out_of_reach = false;                      // the target was clamped
  ArmTrig trig{};                                 // sines and cosines of θd
};

// Positions only (θd of a reachable or clamped point).
Eigen::Vector2d inverseKinematicsPosition(const ArmParams& arm, const Eigen::Vector2d& p,
                                          bool* clamped = nullptr);

JointReference inverseKinematics(const ArmParams& arm, const CartesianSample& target);

}  // namespace implab
