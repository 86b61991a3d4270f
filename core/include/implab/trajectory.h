// Desired Cartesian trajectories Pd(t) in closed form: position, velocity and acceleration.
//
// Kinds (every one holds its final point once it has ended, so a run may outlast it; a motion
// starts at t = 0 itself, so the sample at t = 0 carries its velocity and acceleration, and
// t < 0 is "before the start", at rest at the first point):
//   ramp       p0 → p1 in time t_end at constant velocity (the paper: (0.1, 0) → (0.4, −0.2), 15 s)
//   hold       p0 for ever
//   segment    p0 → p1 at constant speed `speed`, starting at t = 0
//   circle     centre c, radius r, period T, phase φ:  p = c + r (cos(ωt+φ), sin(ωt+φ)), ω = 2π/T
//   waypoints  straight lines through `points` at constant speed, with parabolic blends of
//              duration `blend` around every interior point (it passes near, not through, them);
//              it starts and ends at rest with a half-blend, so velocity is continuous throughout.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace implab {

enum class TrajectoryKind { kRamp, kHold, kSegment, kCircle, kWaypoints };

const char* trajectoryKindName(TrajectoryKind k);
bool parseTrajectoryKind(const std::string& name, TrajectoryKind* out);

struct TrajectoryParams {
  TrajectoryKind kind = TrajectoryKind::kRamp;
  double x0 = 0.1, y0 = 0.0;            // start (ramp, hold, segment) [m]
  double x1 = 0.4, y1 = -0.2;           // end (ramp, segment) [m]
  double t_end = 15.0;                  // ramp duration [s]
  double speed = 0.02;                  // segment and waypoint speed [m/s]
  double cx = 0.16, cy = 0.0;           // circle centre [m]
  double radius = 0.05;                 // circle radius [m]
  double period = 4.0;                  // circle period [s]
  double phase_deg = 0.0;               // circle phase at t = 0 [deg]
  std::vector<Eigen::Vector2d> points;  // waypoints [m]
  double blend = 0.5;                   // waypoint blend duration [s]
};

// A sample of the desired trajectory [m, m/s, m/s²].
struct CartesianSample {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
};

// A trajectory built from validated parameters; sampling does not allocate.
class Trajectory {
 public:
  explicit Trajectory(const TrajectoryParams& params);
  CartesianSample sample(double t) const;
  // Time at which the trajectory reaches its final point; +inf for the circle, 0 for hold.
  double endTime() const;

 private:
  CartesianSample sampleWaypoints(double t) const;

  TrajectoryParams p_;
  std::vector<double> times_;         // waypoint times T_i [s]
  std::vector<Eigen::Vector2d> vel_;  // segment velocities, with zero before and after [m/s]
};

// Problems with the trajectory that a single key's range cannot express; empty when valid.
std::string trajectoryProblem(const TrajectoryParams& p);

}  // namespace implab
