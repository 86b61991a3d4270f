// Computed-torque control in joint space (core/MODEL.md, "Inner loop").
//
//   u = M(θ) [θ̈d + Kv (θ̇d − θ̇) + Kp (θd − θ)] + C(θ, θ̇) + G(θ)
// with the plant's own M, C, G (a perfect model); the contact force is not fed forward.
// θd − θ is wrapped to (−π, π], so a reference that crosses ±π (atan2's cut) is not taken the long
// way round; for |θd − θ| < π this is the law above exactly.
#pragma once

#include "implab/arm_model.h"
#include "implab/inverse_kinematics.h"

namespace implab {

struct ControlGains {
  double kp = 4000.0;  // position gain Kp [1/s²]
  double kv = 2000.0;  // velocity gain Kv [1/s]
};

Eigen::Vector2d computedTorque(const ArmParams& arm, const ControlGains& gains, const JointState& s,
                               const JointReference& ref);
// The same with the trigonometry of s.q already at hand.
Eigen::Vector2d computedTorque(const ArmParams& arm, const ControlGains& gains, const JointState& s,
                               const ArmTrig& t, const JointReference& ref);

// Spectral radius of the sampled inner loop's error map with a = −Kp e − Kv ė held over a step h:
//   A = [[1 − Kp h²/2, h − Kv h²/2], [−Kp h, 1 − Kv h]]   (stable iff < 1).
double innerLoopSpectralRadius(double kp, double kv, double h);
// Spectral radius of the impedance filter's sampled map m ë + d ė + k e = 0 under MODEL.md's
// semi-implicit Euler (ė' = ė + h ë, e' = e + h ė'), state (e, ė):
//   A = [[1 − h² k/m, h − h² d/m], [−h k/m, 1 − h d/m]]   (stable iff < 1; m > 0).
double filterSpectralRadius(double m, double d, double k, double h);
// max |λ| of [[a11, a12], [a21, a22]].
double spectralRadius2x2(double a11, double a12, double a21, double a22);

// Wraps an angle to (−π, π].
double wrapAngle(double a);

}  // namespace implab
