// A known force applied to the end effector, to measure the impedance the closed loop achieves.
//
// F(t) is the force the probe applies ON the end effector [N, world frame], along the unit
// direction d:
//   chirp  F = A w(t) sin φ(t) d for t0 ≤ t < t0 + T, an exponential sweep from f0 to f1 [Hz]:
//          φ(t) = 2π f0 T / ln(f1/f0) · ((f1/f0)^((t−t0)/T) − 1); w is a raised-cosine taper over
//          the first and last 5 % of T so the force starts and ends at zero with zero slope;
//          zero outside
//   step   F = A d for t ≥ t0, zero before
// As a wrist sensor would read it, it contributes f = −F to the force of the arm on its
// surroundings (environment.h). The simulator holds it over each step, as it holds u: the
// value at t_k enters the sensed f_k and the plant over [t_k, t_k + h].
#pragma once

#include <Eigen/Core>

namespace implab {

enum class ProbeKind { kNone, kChirp, kStep };

struct ForceProbe {
  ProbeKind kind = ProbeKind::kNone;
  Eigen::Vector2d direction{1.0, 0.0};  // unit direction d, world frame
  double amplitude = 0.2;               // A [N]
  double start = 1.0;                   // t0 [s]
  double duration = 30.0;               // chirp sweep T [s]
  double f0 = 0.1, f1 = 50.0;           // chirp start and end frequency [Hz]
};

// F(t) [N]; zero for kNone.
Eigen::Vector2d probeForce(const ForceProbe& p, double t);

}  // namespace implab
