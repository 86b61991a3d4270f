#include "implab/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "implab/reproducible_math.h"

namespace implab {

namespace {
struct KindName {
  TrajectoryKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {{TrajectoryKind::kRamp, "ramp"},
                                   {TrajectoryKind::kHold, "hold"},
                                   {TrajectoryKind::kSegment, "segment"},
                                   {TrajectoryKind::kCircle, "circle"},
                                   {TrajectoryKind::kWaypoints, "waypoints"}};

// Constant-velocity motion from a to b over [0, duration), holding a before and b from the end
// on. The motion starts at t = 0 itself: a sample at t = 0 already has the velocity (MODEL.md:
// the first step feeds it forward).
CartesianSample linear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double duration,
                       double t) {
  CartesianSample s;
  if (t < 0.0) {
    s.p = a;
  } else if (duration <= 0.0 || t >= duration) {
    s.p = b;
  } else {
    s.v = (b - a) / duration;
    s.p = a + s.v * t;
  }
  return s;
}
}  // namespace

const char* trajectoryKindName(TrajectoryKind k) {
  for (const auto& kn : kKindNames)
    if (kn.kind == k) return kn.name;
  return "?";
}

bool parseTrajectoryKind(const std::string& name, TrajectoryKind* out) {
  for (const auto& kn : kKindNames) {
    if (name == kn.name) {
      *out = kn.kind;
      return true;
    }
  }
  return false;
}

std::string trajectoryProblem(const TrajectoryParams& p) {
  if (p.kind != TrajectoryKind::kWaypoints) return {};
  std::ostringstream os;
  if (p.points.size() < 2) {
    os << "trajectory.points has " << p.points.size()
       << " point(s); a waypoint trajectory needs at least 2";
    return os.str();
  }
  for (size_t j = 0; j + 1 < p.points.size(); ++j) {
    const double duration = (p.points[j + 1] - p.points[j]).norm() / p.speed;
    if (duration < p.blend) {
      os << "trajectory.points " << j << " and " << j + 1 << " are " << duration
         << " s apart at trajectory.speed = " << p.speed
         << " m/s, less than trajectory.blend = " << p.blend
         << " s; blends would overlap (move the points apart, slow down or shorten the blend)";
      return os.str();
    }
  }
  return {};
}

Trajectory::Trajectory(const TrajectoryParams& params) : p_(params) {
  if (p_.kind != TrajectoryKind::kWaypoints) return;
  const size_t n = p_.points.size();
  times_.resize(n);
  vel_.assign(n + 1, Eigen::Vector2d::Zero());
  // The first blend starts at rest at t = 0, so the first waypoint's nominal time is blend / 2.
  times_[0] = 0.5 * p_.blend;
  for (size_t j = 0; j + 1 < n; ++j) {
    const Eigen::Vector2d d = p_.points[j + 1] - p_.points[j];
    const double duration = d.norm() / p_.speed;
    times_[j + 1] = times_[j] + duration;
    vel_[j + 1] = d / duration;
  }
}

double Trajectory::endTime() const {
  switch (p_.kind) {
    case TrajectoryKind::kRamp: return p_.t_end;
    case TrajectoryKind::kHold: return 0.0;
    case TrajectoryKind::kSegment:
      return (Eigen::Vector2d(p_.x1, p_.y1) - Eigen::Vector2d(p_.x0, p_.y0)).norm() / p_.speed;
    case TrajectoryKind::kCircle: return std::numeric_limits<double>::infinity();
    case TrajectoryKind::kWaypoints: return times_.empty() ? 0.0 : times_.back() + 0.5 * p_.blend;
  }
  return 0.0;
}

CartesianSample Trajectory::sample(double t) const {
  const Eigen::Vector2d p0(p_.x0, p_.y0), p1(p_.x1, p_.y1);
  switch (p_.kind) {
    case TrajectoryKind::kRamp: return linear(p0, p1, p_.t_end, t);
    case TrajectoryKind::kHold: return linear(p0, p0, 0.0, t);
    case TrajectoryKind::kSegment: return linear(p0, p1, (p1 - p0).norm() / p_.speed, t);
    case TrajectoryKind::kCircle: {
      const double w = 2.0 * M_PI / p_.period;
      const double a = w * t + p_.phase_deg * (M_PI / 180.0);
      double c, s;
      reproducibleSinCos(a, &s, &c);
      CartesianSample out;
      out.p = Eigen::Vector2d(p_.cx, p_.cy) + p_.radius * Eigen::Vector2d(c, s);
      out.v = p_.radius * w * Eigen::Vector2d(-s, c);
      out.a = -p_.radius * w * w * Eigen::Vector2d(c, s);
      return out;
    }
    case TrajectoryKind::kWaypoints: return sampleWaypoints(t);
  }
  return {};
}

CartesianSample Trajectory::sampleWaypoints(double t) const {
  const double tb = p_.blend;
  CartesianSample s;
  if (t < 0.0) {  // at t = 0 the first blend has begun: at rest, but already accelerating
    s.p = p_.points.front();
    return s;
  }
  if (t >= times_.back() + 0.5 * tb) {
    s.p = p_.points.back();
    return s;
  }
  // The waypoint whose blend window [T_i − tb/2, T_i + tb/2] could hold t: the last T_i ≤ t + tb/2.
  const auto it = std::upper_bound(times_.begin(), times_.end(), t + 0.5 * tb);
  const size_t i = static_cast<size_t>(it - times_.begin()) - 1;
  const double dt = t - times_[i];
  if (dt <= 0.5 * tb) {  // inside blend i: constant acceleration from v_in to v_out
    const Eigen::Vector2d& v_in = vel_[i];
    const Eigen::Vector2d& v_out = vel_[i + 1];
    const double tau = dt + 0.5 * tb;
    s.a = (v_out - v_in) / tb;
    s.v = v_in + s.a * tau;
    s.p = p_.points[i] + v_in * dt + 0.5 * s.a * tau * tau;
  } else {  // on the straight segment i → i+1
    s.v = vel_[i + 1];
    s.p = p_.points[i] + s.v * dt;
  }
  return s;
}

}  // namespace implab
