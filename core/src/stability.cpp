#include "implab/stability.h"

#include <cmath>
#include <sstream>

#include "implab/computed_torque.h"

namespace implab {

namespace {
constexpr double kLightDamping = 0.1;  // below this ζ a mode rings for many periods

Mode mode(double m, double d, double k) {
  Mode md;
  if (m <= 0.0 || k <= 0.0) return md;
  md.wn = std::sqrt(k / m);
  md.zeta = dampingRatio(m, d, k);
  return md;
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}
}  // namespace

double alongDirection(const Eigen::Vector2d& per_axis, const Eigen::Vector2d& n) {
  return per_axis(0) * n(0) * n(0) + per_axis(1) * n(1) * n(1);
}

double stiffnessAlong(const Eigen::Vector2d& per_axis, const Eigen::Vector2d& n) {
  // At rest k e = F n per axis, so e moves along n by (nx²/kx + ny²/ky) F. Written without the
  // divisions so that an axis along which n has no part drops out exactly.
  const double kx = per_axis(0), ky = per_axis(1), nx2 = n(0) * n(0), ny2 = n(1) * n(1);
  if (ny2 == 0.0) return kx;
  if (nx2 == 0.0) return ky;
  const double den = nx2 * ky + ny2 * kx;
  return den > 0.0 ? kx * ky / den : 0.0;
}

double seriesStiffness(const Scenario& sc) {
  if (!sc.wall.enabled) return 0.0;
  const bool rigid = sc.wall.rigid;  // no spring: the wall gives no way (Ke → ∞)
  const double ke = sc.wall.ke;
  if (!sc.impedance.enabled) return rigid ? 0.0 : ke;  // Pr = Pd: nor does the filter (Kt → ∞)
  const double kt = stiffnessAlong(sc.impedance.kt, wallNormal(sc.wall.normal_deg));
  if (rigid) return kt;
  return kt + ke > 0.0 ? kt * ke / (kt + ke) : 0.0;
}

double dampingRatio(double m, double d, double k) {
  return m > 0.0 && k > 0.0 ? d / (2.0 * std::sqrt(m * k)) : 0.0;
}

double dampingForRatio(double zeta, double m, double k) { return zeta * 2.0 * std::sqrt(m * k); }

StabilityReport analyzeStability(const Scenario& sc) {
  StabilityReport r;
  const Eigen::Vector2d n = wallNormal(sc.wall.normal_deg);
  const double mt = alongDirection(sc.impedance.mt, n), dt = alongDirection(sc.impedance.dt, n);
  const double kt = alongDirection(sc.impedance.kt, n);
  const double ke = sc.wall.ke, be = sc.wall.be, h = sc.sim.step;
  r.free_space = mode(mt, dt, kt);
  r.contact = mode(mt, dt + be, kt + ke);
  const double kp = sc.control.kp, kv = sc.control.kv;
  const std::complex<double> disc = std::sqrt(std::complex<double>(kv * kv - 4.0 * kp));
  r.inner_poles[0] = 0.5 * (-kv + disc);
  r.inner_poles[1] = 0.5 * (-kv - disc);
  r.kv_h = kv * h;
  r.contact_wn_h = r.contact.wn * h;
  r.inner_radius = innerLoopSpectralRadius(kp, kv, h);
  if (sc.impedance.enabled && mt > 0.0) {
    r.filter_radius_free = filterSpectralRadius(mt, dt, kt, h);
    if (sc.wall.enabled) r.filter_radius_contact = filterSpectralRadius(mt, dt + be, kt + ke, h);
  }

  // An undamped filter's map has |λ| = 1 exactly (it neither grows nor decays): not a divergence,
  // so a radius counts as unstable only above 1 by more than round-off.
  constexpr double kMarginal = 1.0 + 1e-9;
  // The worst finding decides; the reason names it.
  if (r.inner_radius >= 1.0) {
    r.verdict = Verdict::kRed;
    r.reason = "sampled inner loop unstable (spectral radius " + fmt(r.inner_radius, 4) +
               " ≥ 1): lower Kv, Kp or the step";
  } else if (sc.impedance.enabled && r.contact_wn_h >= 2.0) {
    r.verdict = Verdict::kRed;
    r.reason = "in-contact mode too fast for the step (ωn·h = " + fmt(r.contact_wn_h) +
               " ≥ 2): the filter will diverge on contact";
  } else if (r.filter_radius_free > kMarginal || r.filter_radius_contact > kMarginal) {
    const bool free = r.filter_radius_free > kMarginal;
    r.verdict = Verdict::kRed;
    r.reason = std::string("impedance filter unstable at this step (spectral radius ") +
               fmt(free ? r.filter_radius_free : r.filter_radius_contact, 4) + " ≥ 1 " +
               (free ? "in free space" : "in contact") + ", Dt·h/Mt = " + fmt(dt * h / mt) +
               "): raise Mt, or lower Dt or the step";
  } else if (sc.impedance.enabled && sc.wall.enabled && r.contact.zeta < kLightDamping) {
    r.verdict = Verdict::kAmber;
    r.reason = "in-contact mode very lightly damped (ζ = " + fmt(r.contact.zeta, 2) +
               "): the force rings after impact; raise Dt";
  } else if (sc.impedance.enabled && r.free_space.zeta < kLightDamping) {
    r.verdict = Verdict::kAmber;
    r.reason = "free-space mode very lightly damped (ζ = " + fmt(r.free_space.zeta, 2) +
               "): the reference oscillates after release; raise Dt";
  } else if (r.kv_h > 1.0 || (sc.impedance.enabled && r.contact_wn_h > 0.5)) {
    r.verdict = Verdict::kAmber;
    r.reason = "close to the discrete limits (Kv·h = " + fmt(r.kv_h) +
               ", ωn·h = " + fmt(r.contact_wn_h) + "): a smaller step is safer";
  } else {
    r.verdict = Verdict::kGreen;
    r.reason = "all modes damped and well inside the discrete limits";
  }
  return r;
}

}  // namespace implab
