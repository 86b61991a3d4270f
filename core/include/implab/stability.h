// Stability figures of a scenario, from its current values (the GUI's stability panel).
//
// Along the wall's normal n (the axis that meets the wall; X for the paper), with Mt, Dt, Kt taken
// along n (nᵀ diag(·) n):
//   free space   ωn = √(Kt/Mt),          ζ = Dt / (2 √(Mt Kt))
//   in contact   ωn = √((Kt+Ke)/Mt),     ζ = (Dt+Be) / (2 √(Mt (Kt+Ke)))
//   inner loop   the roots of s² + Kv s + Kp
//   discrete     Kv·h against 2 (the inner loop's limit for small Kp), ωn·h of the in-contact mode
//                against 2 (semi-implicit Euler's limit for an oscillator), and the spectral
//                radius of the sampled inner loop (computed_torque.h), and those of the impedance
//                filter's semi-implicit Euler map in free space and in contact (computed_torque.h:
//                with Dt·h/Mt above 2 it diverges whatever ωn·h says).
#pragma once

#include <complex>
#include <string>

#include "implab/scenario.h"

namespace implab {

struct Mode {
  double wn = 0.0;    // natural frequency [rad/s]
  double zeta = 0.0;  // damping ratio [-]
};

enum class Verdict { kGreen, kAmber, kRed };

struct StabilityReport {
  Mode free_space;
  Mode contact;
  std::complex<double> inner_poles[2];  // [1/s]
  double kv_h = 0.0;                    // Kv·h [-], limit 2
  double contact_wn_h = 0.0;            // ωn·h of the in-contact mode [-], limit 2
  double inner_radius = 0.0;            // spectral radius of the sampled inner loop, limit 1
  // Spectral radii of the impedance filter's sampled map (computed_torque.h), limit 1: free
  // space (Mt, Dt, Kt) and in contact (Mt, Dt + Be, Kt + Ke); 0 with the filter off.
  double filter_radius_free = 0.0;
  double filter_radius_contact = 0.0;
  Verdict verdict = Verdict::kGreen;
  std::string reason;  // one line
};

StabilityReport analyzeStability(const Scenario& sc);

// A per-axis (X, Y) gain taken along the unit direction n: nᵀ diag(g) n.
double alongDirection(const Eigen::Vector2d& per_axis, const Eigen::Vector2d& n);
// A per-axis (X, Y) stiffness as a spring along the unit direction n, for a force along n: the
// inverse of the compliance nᵀ diag(k)⁻¹ n, kx·ky / (nx²·ky + ny²·kx) (kx along X, ky along Y; 0
// when an axis n has a part along has no stiffness).
double stiffnessAlong(const Eigen::Vector2d& per_axis, const Eigen::Vector2d& n);
// Kt·Ke/(Kt+Ke), Kt along the wall's normal (stiffnessAlong): target and wall springs in series
// [N/m]. Ke alone with the filter off (Kt → ∞), Kt alone for the Box2D plant's rigid wall
// (Ke → ∞), 0 with neither or without a wall. Times the reference's penetration it predicts the
// settled contact force: the one definition of f_pred (core/MODEL.md, "Run metrics"), for the
// metrics, the plots and the sweeps.
double seriesStiffness(const Scenario& sc);
// ζ = D / (2 √(M K)) [-]; 0 when M or K is not positive.
double dampingRatio(double m, double d, double k);
// D = 2 ζ √(M K): the damping that gives the ratio ζ (ζ = 1: critical).
double dampingForRatio(double zeta, double m, double k);

}  // namespace implab
