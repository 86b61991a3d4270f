#include "batch/lane_loader.h"

#include <cmath>

#include "implab/inverse_kinematics.h"
#include "implab/simulator.h"
#include "implab/wall.h"

namespace implab::batch {

void loadLane(LaneArrays& a, std::size_t lane, const Scenario& sc) {
  auto set = [&](Field f, double v) { a.at(f, lane) = v; };
  for (int f = 0; f < kFieldCount; ++f) set(Field(f), 0.0);
  const ArmParams& arm = sc.arm;
  set(kL1, arm.l1), set(kL2, arm.l2), set(kM1, arm.m1), set(kM2, arm.m2), set(kG, arm.g);
  set(kKp, sc.control.kp), set(kKv, sc.control.kv);
  const ImpedanceParams& imp = sc.impedance;
  set(kMt1, imp.mt(0)), set(kMt2, imp.mt(1)), set(kDt1, imp.dt(0)), set(kDt2, imp.dt(1));
  set(kKt1, imp.kt(0)), set(kKt2, imp.kt(1)), set(kImpOn, imp.enabled ? 1.0 : 0.0);
  const Eigen::Vector2d n = wallNormal(sc.wall.normal_deg);
  set(kWallOn, sc.wall.enabled ? 1.0 : 0.0), set(kWx, sc.wall.x), set(kWy, sc.wall.y);
  set(kN1, n(0)), set(kN2, n(1)), set(kKe, sc.wall.ke), set(kBe, sc.wall.be);
  set(kH, sc.sim.step), set(kHalfH, 0.5 * sc.sim.step), set(kSixthH, sc.sim.step / 6.0);
  const int decimals = stepDecimals(sc.sim.step);  // t_k on h's decimal grid, as the Simulator's
  double scale = 1.0;  // 10^d, exact (a product of exact powers of ten below 1e22)
  for (int j = 0; j < decimals; ++j) scale *= 10.0;
  set(kTScale, decimals < 0 ? 0.0 : scale);
  set(kRMax, arm.l1 + arm.l2 - kReachMargin), set(kRMin, std::abs(arm.l1 - arm.l2) + kReachMargin);

  // The trajectory as Trajectory::sample computes it (trajectory.cpp): a linear move a → b over
  // [0, dur) at v = (b − a) / dur, or the circle.
  const TrajectoryParams& tp = sc.trajectory;
  const Eigen::Vector2d p0(tp.x0, tp.y0), p1(tp.x1, tp.y1);
  Eigen::Vector2d b = p1;
  double dur = 0.0;
  switch (tp.kind) {
    case TrajectoryKind::kRamp: dur = tp.t_end; break;
    case TrajectoryKind::kHold: b = p0; break;
    case TrajectoryKind::kSegment: dur = (p1 - p0).norm() / tp.speed; break;
    case TrajectoryKind::kCircle:
    case TrajectoryKind::kWaypoints: break;  // waypoints are not batch-eligible
  }
  const Eigen::Vector2d v = dur > 0.0 ? Eigen::Vector2d((b - p0) / dur) : Eigen::Vector2d::Zero();
  set(kCircle, tp.kind == TrajectoryKind::kCircle ? 1.0 : 0.0);
  set(kTa1, p0(0)), set(kTa2, p0(1)), set(kTb1, b(0)), set(kTb2, b(1));
  set(kTv1, v(0)), set(kTv2, v(1)), set(kTDur, dur);
  set(kCx, tp.cx), set(kCy, tp.cy), set(kRadius, tp.radius);
  set(kOmega, 2.0 * M_PI / tp.period), set(kPhase, tp.phase_deg * (M_PI / 180.0));

  // Simulator::reset: θ = IK(Pd(0)) by the scalar code itself, θ̇ = 0, e = ė = 0.
  const Eigen::Vector2d q = inverseKinematicsPosition(arm, Trajectory(tp).sample(0.0).p);
  set(kQ1, q(0)), set(kQ2, q(1));
  set(kActive, 1.0), set(kFresh, 1.0);
}

void clearLane(LaneArrays& a, std::size_t lane) {
  for (Field f : {kQ1, kQ2, kQd1, kQd2, kE1, kE2, kEd1, kEd2, kU1, kU2, kA1, kA2, kEdd1, kEdd2,
                  kActive, kFresh, kSuspect})
    a.at(f, lane) = 0.0;
}

void padLanes(LaneArrays& a, const Scenario& sc) {
  for (std::size_t lane = 0; lane < LaneArrays::kLanes; ++lane) {
    loadLane(a, lane, sc);
    clearLane(a, lane);
  }
}

}  // namespace implab::batch
