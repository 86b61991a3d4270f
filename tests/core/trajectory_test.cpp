// Trajectories: velocity and acceleration against finite differences of position, continuity of
// the waypoint blends, end points and holding.
#include "implab/trajectory.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace implab {
namespace {

TrajectoryParams paperRamp() { return TrajectoryParams{}; }

TrajectoryParams circle() {
  TrajectoryParams p;
  p.kind = TrajectoryKind::kCircle;
  p.cx = 0.1, p.cy = 0.05, p.radius = 0.04, p.period = 3.0, p.phase_deg = 30.0;
  return p;
}

TrajectoryParams waypoints() {
  TrajectoryParams p;
  p.kind = TrajectoryKind::kWaypoints;
  p.points = {{0.1, 0.0}, {0.2, 0.05}, {0.2, -0.05}, {0.12, -0.1}};
  p.speed = 0.05;
  p.blend = 0.4;
  return p;
}

// v ≈ dp/dt and a ≈ dv/dt by central differences wherever the motion is smooth (away from the
// instants where a piecewise trajectory switches).
void expectConsistent(const Trajectory& traj, double t0, double t1, double skip_near = -1) {
  const double eps = 1e-6;
  for (double t = t0; t <= t1; t += 0.01237) {
    if (skip_near >= 0 && std::abs(std::remainder(t, skip_near)) < 1e-3) continue;
    const CartesianSample s = traj.sample(t);
    const Eigen::Vector2d v = (traj.sample(t + eps).p - traj.sample(t - eps).p) / (2 * eps);
    const Eigen::Vector2d a = (traj.sample(t + eps).v - traj.sample(t - eps).v) / (2 * eps);
    EXPECT_LT((s.v - v).norm(), 1e-8) << "t = " << t;
    EXPECT_LT((s.a - a).norm(), 1e-6) << "t = " << t;
  }
}

TEST(Trajectory, PaperRampMatchesModel) {
  const Trajectory traj(paperRamp());
  for (double t : {0.0, 3.0, 7.5, 14.9}) {
    const CartesianSample s = traj.sample(t);
    EXPECT_NEAR(s.p(0), 0.1 + 0.3 / 15 * t, 1e-15);
    EXPECT_NEAR(s.p(1), -0.2 / 15 * t, 1e-15);
  }
  EXPECT_NEAR(traj.sample(1.0).v(0), 0.02, 1e-15);
  EXPECT_EQ(traj.sample(20.0).p, Eigen::Vector2d(0.4, -0.2));  // holds its final point
  EXPECT_EQ(traj.sample(20.0).v, Eigen::Vector2d::Zero());
  EXPECT_EQ(traj.endTime(), 15.0);
}

// MODEL.md: the ramp's velocity holds from t = 0 itself; only t < 0 is before the start.
TEST(Trajectory, RampAndSegmentMoveFromTimeZeroItself) {
  const Trajectory ramp(paperRamp());
  const CartesianSample s0 = ramp.sample(0.0);
  EXPECT_EQ(s0.p, Eigen::Vector2d(0.1, 0.0));
  EXPECT_NEAR(s0.v(0), 0.3 / 15, 1e-17);
  EXPECT_NEAR(s0.v(1), -0.2 / 15, 1e-17);
  EXPECT_EQ(s0.a, Eigen::Vector2d::Zero());
  EXPECT_EQ(ramp.sample(-1e-9).v, Eigen::Vector2d::Zero());  // before the start: at rest
  EXPECT_EQ(ramp.sample(-1e-9).p, Eigen::Vector2d(0.1, 0.0));
  EXPECT_EQ(ramp.sample(15.0).v, Eigen::Vector2d::Zero());  // the end: held

  TrajectoryParams p;
  p.kind = TrajectoryKind::kSegment;
  p.x0 = 0.1, p.y0 = 0.1, p.x1 = 0.13, p.y1 = 0.14;
  p.speed = 0.01;
  const CartesianSample g0 = Trajectory(p).sample(0.0);
  EXPECT_EQ(g0.p, Eigen::Vector2d(0.1, 0.1));
  EXPECT_NEAR(g0.v(0), 0.006, 1e-17);  // 0.01 m/s along (3, 4)/5
  EXPECT_NEAR(g0.v(1), 0.008, 1e-17);
}

// Waypoints start at rest, with the first half-blend's constant acceleration already at t = 0.
TEST(Trajectory, WaypointsStartAtRestButAccelerateFromTimeZero) {
  const TrajectoryParams p = waypoints();
  const Trajectory traj(p);
  const Eigen::Vector2d d = p.points[1] - p.points[0];
  const Eigen::Vector2d a0 = d / d.norm() * p.speed / p.blend;  // from rest to v_1 in one blend
  const CartesianSample s0 = traj.sample(0.0);
  EXPECT_EQ(s0.p, p.points.front());
  EXPECT_EQ(s0.v, Eigen::Vector2d::Zero());
  EXPECT_LT((s0.a - a0).norm(), 1e-15) << s0.a.transpose() << " vs " << a0.transpose();
  EXPECT_EQ(traj.sample(-1e-9).a, Eigen::Vector2d::Zero());
}

TEST(Trajectory, SegmentMovesAtItsSpeed) {
  TrajectoryParams p;
  p.kind = TrajectoryKind::kSegment;
  p.x0 = 0.1, p.y0 = 0.1, p.x1 = 0.1 + 0.03, p.y1 = 0.1 + 0.04;  // 5 cm
  p.speed = 0.01;
  const Trajectory traj(p);
  EXPECT_NEAR(traj.endTime(), 5.0, 1e-12);
  EXPECT_NEAR(traj.sample(2.0).v.norm(), 0.01, 1e-15);
  EXPECT_TRUE(traj.sample(6.0).p.isApprox(Eigen::Vector2d(0.13, 0.14)));
}

TEST(Trajectory, HoldStaysPut) {
  TrajectoryParams p;
  p.kind = TrajectoryKind::kHold;
  p.x0 = 0.15, p.y0 = 0.02;
  const Trajectory traj(p);
  EXPECT_EQ(traj.sample(3.0).p, Eigen::Vector2d(0.15, 0.02));
  EXPECT_EQ(traj.sample(3.0).v, Eigen::Vector2d::Zero());
}

TEST(Trajectory, CircleDerivativesAndRadius) {
  const Trajectory traj(circle());
  expectConsistent(traj, 0.0, 6.0);
  for (double t = 0; t < 6; t += 0.5)
    EXPECT_NEAR((traj.sample(t).p - Eigen::Vector2d(0.1, 0.05)).norm(), 0.04, 1e-15);
  EXPECT_NEAR(traj.sample(1.0).v.norm(), 0.04 * 2 * M_PI / 3.0, 1e-15);
}

TEST(Trajectory, WaypointsAreSmoothAndEndAtRest) {
  const TrajectoryParams p = waypoints();
  const Trajectory traj(p);
  // Velocity is continuous everywhere: compare just before and after every instant on a grid.
  for (double t = 0.0; t < traj.endTime() + 0.5; t += 1e-3) {
    const Eigen::Vector2d jump = traj.sample(t + 1e-9).v - traj.sample(t - 1e-9).v;
    EXPECT_LT(jump.norm(), 1e-6) << "t = " << t;
  }
  EXPECT_EQ(traj.sample(0.0).p, p.points.front());
  EXPECT_EQ(traj.sample(traj.endTime()).p, p.points.back());
  EXPECT_LT(traj.sample(traj.endTime() - 1e-9).v.norm(), 1e-6);
  // On a straight stretch it moves at the given speed along the segment.
  const double t_mid = 0.2 + (0.05 * std::sqrt(5.0)) / 0.05 / 2;  // middle of segment 0
  EXPECT_NEAR(traj.sample(t_mid).v.norm(), 0.05, 1e-12);
  EXPECT_LT(traj.sample(t_mid).a.norm(), 1e-12);
}

TEST(Trajectory, WaypointDerivativesMatchDifferences) {
  const Trajectory traj(waypoints());
  const double eps = 1e-6;
  for (double t = 0.003; t < traj.endTime(); t += 0.0173) {
    const Eigen::Vector2d v = (traj.sample(t + eps).p - traj.sample(t - eps).p) / (2 * eps);
    EXPECT_LT((traj.sample(t).v - v).norm(), 1e-7) << t;
  }
}

TEST(Trajectory, OverlappingBlendsAreRefused) {
  TrajectoryParams p = waypoints();
  p.blend = 5.0;
  EXPECT_NE(trajectoryProblem(p).find("blends would overlap"), std::string::npos);
  p.points = {{0.1, 0.0}};
  EXPECT_NE(trajectoryProblem(p).find("at least 2"), std::string::npos);
  EXPECT_TRUE(trajectoryProblem(waypoints()).empty());
}

}  // namespace
}  // namespace implab
