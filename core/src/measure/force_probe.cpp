#include "implab/force_probe.h"

#include <cmath>

namespace implab {

namespace {
constexpr double kTaper = 0.05;  // fraction of the sweep tapered at each end

double chirp(const ForceProbe& p, double t) {
  const double s = t - p.start;
  if (s < 0.0 || s >= p.duration) return 0.0;
  const double k = p.f1 / p.f0;
  const double phase =
      2.0 * M_PI * p.f0 * p.duration / std::log(k) * (std::pow(k, s / p.duration) - 1.0);
  const double edge = kTaper * p.duration;
  double w = 1.0;
  if (s < edge)
    w = 0.5 * (1.0 - std::cos(M_PI * s / edge));
  else if (s > p.duration - edge)
    w = 0.5 * (1.0 - std::cos(M_PI * (p.duration - s) / edge));
  return w * std::sin(phase);
}
}  // namespace

Eigen::Vector2d probeForce(const ForceProbe& p, double t) {
  switch (p.kind) {
    case ProbeKind::kChirp: return p.amplitude * chirp(p, t) * p.direction;
    case ProbeKind::kStep:
      return t >= p.start ? Eigen::Vector2d(p.amplitude * p.direction) : Eigen::Vector2d::Zero();
    case ProbeKind::kNone: break;
  }
  return Eigen::Vector2d::Zero();
}

}  // namespace implab
