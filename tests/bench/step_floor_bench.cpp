// The floor under the single-run step: MODEL.md's closed loop for the paper scenario and nothing
// else, written as one loop with every constant folded at compile time (the arm, the gains, the
// wall's normal along −X), no energy account, no snapshot, no metrics, no events, no perturbation
// or probe. It uses core's own reproducible sines, cosines and atan2 and its stage trigonometry
// (ArmTrig::of, ArmTrig::shifted), so it does the Simulator's arithmetic and no more. Its time is
// what the model costs on this machine; the Simulator's step (BM_StepAnalytic, BM_PaperRun15s)
// costs that plus its general features. Before timing, its final state is checked against the
// Simulator's: a floor that computed something else would prove nothing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "implab/arm_model.h"
#include "implab/reproducible_math.h"
#include "implab/run.h"
#include "implab/scenario_io.h"

namespace implab {
namespace {

constexpr double l1 = 0.16, l2 = 0.16, m1 = 1.0, m2 = 1.0, g = 9.81;
constexpr double wall_x = 0.2, ke = 2000.0, be = 0.1;  // the face at X = 0.2 m, n = (−1, 0)
constexpr double mt = 2.0, dt = 2.0, kt = 90.0, kp = 4000.0, kv = 2000.0, h = 1e-4;
constexpr double vx_d = 0.3 / 15.0, vy_d = -0.2 / 15.0;  // Pd(t) = (0.1, 0) + t·(vx_d, vy_d)
constexpr long kSteps = 150000;                          // 15 s

struct Joints {
  double q0, q1, qd0, qd1;
};

// θ̈ from M θ̈ = u − Jᵀ f − C − G at a stage, the wall's force f = (max(0, Ke δ + Be δ̇), 0).
inline void stage(const ArmTrig& t, double qd0, double qd1, double u0, double u1, double* a0,
                  double* a1) {
  const double j00 = -l1 * t.s1 - l2 * t.s12, j01 = -l2 * t.s12;
  const double x0 = l1 * t.c1 + l2 * t.c12;
  const double pen = x0 - wall_x, rate = j00 * qd0 + j01 * qd1;
  const double f0 = pen > 0.0 ? std::max(0.0, ke * pen + be * rate) : 0.0;
  const double m01 = m2 * l2 * l2 + m2 * l1 * l2 * t.c2, m11 = m2 * l2 * l2;
  const double m00 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * t.c2;
  const double hc = m2 * l1 * l2 * t.s2;
  const double g1 = m2 * g * l2 * t.c12, g0 = (m1 + m2) * g * l1 * t.c1 + g1;
  const double b0 = u0 - j00 * f0 + hc * (2.0 * qd0 * qd1 + qd1 * qd1) - g0;
  const double b1 = u1 - j01 * f0 - hc * qd0 * qd0 - g1;
  const double inv_det = 1.0 / (m00 * m11 - m01 * m01);
  *a0 = (m11 * b0 - m01 * b1) * inv_det;
  *a1 = (m00 * b1 - m01 * b0) * inv_det;
}

// The paper run from θ = IK(Pd(0)), θ̇ = 0; returns the final joint state.
Joints floorRun(const Eigen::Vector2d& q_start) {
  Joints s{q_start(0), q_start(1), 0.0, 0.0};
  double e0 = 0.0, e1 = 0.0, ed0 = 0.0, ed1 = 0.0;
  constexpr double r_max = l1 + l2 - 1e-4;
  for (long k = 0; k < kSteps; ++k) {
    const double t = static_cast<double>(k) * h;
    // Sensors and the filter's ë.
    const ArmTrig tr = ArmTrig::of(Eigen::Vector2d(s.q0, s.q1));
    const double x0 = l1 * tr.c1 + l2 * tr.c12;
    const double xd0 = (-l1 * tr.s1 - l2 * tr.s12) * s.qd0 + (-l2 * tr.s12) * s.qd1;
    const double pen = x0 - wall_x;
    const double f0 = pen > 0.0 ? std::max(0.0, ke * pen + be * xd0) : 0.0;
    const double edd0 = (f0 - dt * ed0 - kt * e0) / mt, edd1 = (-dt * ed1 - kt * e1) / mt;
    // Pr and the reach clamp.
    double px = 0.1 + vx_d * t - e0, py = vy_d * t - e1;
    double vx = vx_d - ed0, vy = vy_d - ed1, ax = -edd0, ay = -edd1;
    const double r = std::sqrt(px * px + py * py);
    if (r > r_max) {
      const double ux = px / r, uy = py / r;
      px = r_max * ux, py = r_max * uy;
      const double dv = ux * vx + uy * vy, da = ux * ax + uy * ay;
      vx -= dv * ux, vy -= dv * uy, ax -= da * ux, ay -= da * uy;
    }
    // Inverse kinematics: angles, then θ̇d = J⁻¹ ṗ and θ̈d = J⁻¹ (p̈ − J̇ θ̇d) at θd.
    const double r2 = px * px + py * py;
    const double d = std::clamp((r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0);
    const double s2 = std::sqrt(1.0 - d * d), k1 = l1 + l2 * d, k2 = l2 * s2;
    double ang[3];
    reproducibleAtan2x3({s2, k2, py}, {d, k1, px}, ang);
    const double qr0 = ang[2] - ang[1], qr1 = ang[0];
    const ArmTrig rt =
        ArmTrig::fromParts((py * k1 - px * k2) / r2, (px * k1 + py * k2) / r2, s2, d);
    const double j00 = -l1 * rt.s1 - l2 * rt.s12, j01 = -l2 * rt.s12;
    const double j10 = l1 * rt.c1 + l2 * rt.c12, j11 = l2 * rt.c12;
    const double inv_j = 1.0 / (j00 * j11 - j01 * j10);
    const double qdr0 = (j11 * vx - j01 * vy) * inv_j, qdr1 = (j00 * vy - j10 * vx) * inv_j;
    const double w = qdr0 + qdr1;
    const double bx = ax + (l1 * rt.c1 * qdr0 + l2 * rt.c12 * w) * qdr0 + l2 * rt.c12 * w * qdr1;
    const double by = ay + (l1 * rt.s1 * qdr0 + l2 * rt.s12 * w) * qdr0 + l2 * rt.s12 * w * qdr1;
    const double qddr0 = (j11 * bx - j01 * by) * inv_j, qddr1 = (j00 * by - j10 * bx) * inv_j;
    // Computed torque u = M a + C + G at the measured state.
    const double a0 = qddr0 + kv * (qdr0 - s.qd0) + kp * (qr0 - s.q0);
    const double a1 = qddr1 + kv * (qdr1 - s.qd1) + kp * (qr1 - s.q1);
    const double m01 = m2 * l2 * l2 + m2 * l1 * l2 * tr.c2, m11 = m2 * l2 * l2;
    const double m00 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * tr.c2;
    const double hc = m2 * l1 * l2 * tr.s2;
    const double g1 = m2 * g * l2 * tr.c12;
    const double u0 = m00 * a0 + m01 * a1 - hc * (2.0 * s.qd0 * s.qd1 + s.qd1 * s.qd1) +
                      (m1 + m2) * g * l1 * tr.c1 + g1;
    const double u1 = m01 * a0 + m11 * a1 + hc * s.qd0 * s.qd0 + g1;
    // RK4 with u held, the wall's force at every stage.
    double k1a, k1b, k2a, k2b, k3a, k3b, k4a, k4b;
    stage(tr, s.qd0, s.qd1, u0, u1, &k1a, &k1b);
    const double v2a = s.qd0 + 0.5 * h * k1a, v2b = s.qd1 + 0.5 * h * k1b;
    stage(tr.shifted({0.5 * h * s.qd0, 0.5 * h * s.qd1}), v2a, v2b, u0, u1, &k2a, &k2b);
    const double v3a = s.qd0 + 0.5 * h * k2a, v3b = s.qd1 + 0.5 * h * k2b;
    stage(tr.shifted({0.5 * h * v2a, 0.5 * h * v2b}), v3a, v3b, u0, u1, &k3a, &k3b);
    const double v4a = s.qd0 + h * k3a, v4b = s.qd1 + h * k3b;
    stage(tr.shifted({h * v3a, h * v3b}), v4a, v4b, u0, u1, &k4a, &k4b);
    s.q0 += (h / 6.0) * (s.qd0 + 2.0 * v2a + 2.0 * v3a + v4a);
    s.q1 += (h / 6.0) * (s.qd1 + 2.0 * v2b + 2.0 * v3b + v4b);
    s.qd0 += (h / 6.0) * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
    s.qd1 += (h / 6.0) * (k1b + 2.0 * k2b + 2.0 * k3b + k4b);
    // The filter, semi-implicit Euler.
    ed0 += h * edd0, ed1 += h * edd1;
    e0 += h * ed0, e1 += h * ed1;
  }
  return s;
}

void BM_StepFloorPaperRun15s(benchmark::State& state) {
  const Scenario sc = builtinScenario("paper");
  Simulator sim(sc);
  const Eigen::Vector2d q_start = sim.snapshot().joints.q;
  RunOptions opts;
  runToEnd(sim, opts);
  const JointState ref = sim.snapshot().joints;
  const Joints got = floorRun(q_start);
  const double dq = std::max(std::abs(got.q0 - ref.q(0)), std::abs(got.q1 - ref.q(1)));
  state.counters["final_dq_rad"] = dq;
  if (!(dq < 1e-9)) {
    state.SkipWithError("the floor's run is not the Simulator's (|dq| >= 1e-9 rad at 15 s)");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(floorRun(q_start));
  state.counters["ns_per_step"] =
      benchmark::Counter(double(kSteps) * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                    benchmark::Counter::kInvert);
}
BENCHMARK(BM_StepFloorPaperRun15s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace implab
