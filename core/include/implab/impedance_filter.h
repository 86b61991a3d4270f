// Position-based impedance (admittance) filter (core/MODEL.md, "Outer loop").
//
// Per axis of the world frame:   Mt ë + Dt ė + Kt e = f,   e = Pd − Pr
// f is the sensed force of the arm on its environment [N]; the filter bends the reference:
//   Pr = Pd − e,  ṗr = ṗd − ė,  p̈r = p̈d − ë.
// Discretised as MODEL.md's "Time stepping": ë_k from (e_k, ė_k, f_k), then semi-implicit Euler
//   ė_{k+1} = ė_k + h ë_k,  e_{k+1} = e_k + h ė_{k+1}.
// Disabled means Pr = Pd: the state is held at zero.
#pragma once

#include <Eigen/Core>

namespace implab {

struct ImpedanceParams {
  bool enabled = true;
  Eigen::Vector2d mt{2.0, 2.0};    // target inertia Mt per axis (X, Y) [kg]
  Eigen::Vector2d dt{2.0, 2.0};    // target damping Dt per axis [N·s/m]
  Eigen::Vector2d kt{90.0, 90.0};  // target stiffness Kt per axis [N/m]
};

struct ImpedanceState {
  Eigen::Vector2d e = Eigen::Vector2d::Zero();   // [m]
  Eigen::Vector2d ed = Eigen::Vector2d::Zero();  // [m/s]
};

// ë from the filter equation [m/s²]; zero when disabled.
Eigen::Vector2d impedanceAccel(const ImpedanceParams& p, const ImpedanceState& s,
                               const Eigen::Vector2d& f);

// One semi-implicit Euler step with the ë computed for this step.
ImpedanceState impedanceAdvance(const ImpedanceState& s, const Eigen::Vector2d& edd, double h);

}  // namespace implab
