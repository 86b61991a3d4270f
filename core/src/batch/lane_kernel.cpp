// One step of MODEL.md's loop for every lane of a LaneArrays, in SIMD across lanes, compiled once
// per x86 target by Highway (foreach_target) and dispatched at run time. Each formula is written
// in the same order of operations as the scalar code (arm_model.cpp, inverse_kinematics.cpp,
// computed_torque.cpp, wall.cpp, analytic_plant.cpp, simulator.cpp), so the only differences from
// the Simulator would come from sin, cos and atan2, and those are SLEEF's deterministic functions
// on both sides (reproducible_math.h): a lane gives the Simulator's bits. The rare angle error
// outside (−π, π] takes the scalar wrapAngle per lane.
//
// implab_core is compiled with -ffp-contract=off: no target may fuse a multiply and an add on its
// own (the scalar code, built for baseline x86-64, has no FMA), so every target gives the same
// bits as the Simulator.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "batch/lane_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "batch/lane_arrays.h"

#ifndef IMPLAB_LANE_KERNEL_ONCE
#define IMPLAB_LANE_KERNEL_ONCE
#include <cmath>

#include "implab/computed_torque.h"
#include "implab/reproducible_math.h"

namespace implab::batch {
constexpr std::size_t kMaxVectorLanes = 16;
}  // namespace implab::batch
#endif

HWY_BEFORE_NAMESPACE();
namespace implab::batch::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V1 = hn::Vec<D>;
using M1 = hn::Mask<D>;

// sin and cos, atan2: SLEEF's deterministic functions at this target's width, which give the
// same bits as the scalar reproducibleSinCos and reproducibleAtan2 (reproducible_math.h) that
// the Simulator uses.
// Clang: the vector calls into libsleef give wrong lanes (found under the ASan build, cause not
// yet known), so Clang builds take the scalar functions lane by lane, correct and slower.
#if (HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL) && !defined(__clang__)
extern "C" {
struct SleefD8x2 {
  __m512d x, y;
};
SleefD8x2 Sleef_cinz_sincosd8_u35avx512fnofma(__m512d);
__m512d Sleef_cinz_atan2d8_u35avx512fnofma(__m512d, __m512d);
}
HWY_INLINE void sinCos1(D, V1 x, V1* s, V1* c) {
  const SleefD8x2 r = Sleef_cinz_sincosd8_u35avx512fnofma(x.raw);
  *s = V1{r.x}, *c = V1{r.y};
}
HWY_INLINE V1 atan2_1(D, V1 y, V1 x) {
  return V1{Sleef_cinz_atan2d8_u35avx512fnofma(y.raw, x.raw)};
}
#elif HWY_TARGET == HWY_AVX2 && !defined(__clang__)
extern "C" {
struct SleefD4x2 {
  __m256d x, y;
};
SleefD4x2 Sleef_cinz_sincosd4_u35avx(__m256d);
__m256d Sleef_cinz_atan2d4_u35avx(__m256d, __m256d);
}
HWY_INLINE void sinCos1(D, V1 x, V1* s, V1* c) {
  const SleefD4x2 r = Sleef_cinz_sincosd4_u35avx(x.raw);
  *s = V1{r.x}, *c = V1{r.y};
}
HWY_INLINE V1 atan2_1(D, V1 y, V1 x) { return V1{Sleef_cinz_atan2d4_u35avx(y.raw, x.raw)}; }
#else
// Other targets (SSE4, SSSE3, scalar; all under Clang): the scalar functions lane by lane.
HWY_INLINE void sinCos1(D d, V1 x, V1* s, V1* c) {
  HWY_ALIGN double xs[kMaxVectorLanes], ss[kMaxVectorLanes], cs[kMaxVectorLanes];
  hn::Store(x, d, xs);
  for (size_t i = 0; i < hn::Lanes(d); ++i) reproducibleSinCos(xs[i], &ss[i], &cs[i]);
  *s = hn::Load(d, ss);
  *c = hn::Load(d, cs);
}
HWY_INLINE V1 atan2_1(D d, V1 y, V1 x) {
  HWY_ALIGN double ys[kMaxVectorLanes], xs[kMaxVectorLanes];
  hn::Store(y, d, ys);
  hn::Store(x, d, xs);
  for (size_t i = 0; i < hn::Lanes(d); ++i) ys[i] = reproducibleAtan2(ys[i], xs[i]);
  return hn::Load(d, ys);
}
#endif

// Two vectors of lanes advanced together: the step is a long serial chain, so one vector at a
// time leaves the core waiting on latencies; two independent chains, interleaved instruction by
// instruction, fill it. V and M are that pair; op:: mirrors the Highway operations on it, each
// lane computed exactly as alone.
struct V {
  V1 a, b;
};
struct M {
  M1 a, b;
};
HWY_INLINE V operator+(V x, V y) { return {x.a + y.a, x.b + y.b}; }
HWY_INLINE V operator-(V x, V y) { return {x.a - y.a, x.b - y.b}; }
HWY_INLINE V operator*(V x, V y) { return {x.a * y.a, x.b * y.b}; }
HWY_INLINE V operator/(V x, V y) { return {x.a / y.a, x.b / y.b}; }
namespace op {
HWY_INLINE V Set(D d, double x) {
  const V1 v = hn::Set(d, x);
  return {v, v};
}
HWY_INLINE V Zero(D d) { return {hn::Zero(d), hn::Zero(d)}; }
HWY_INLINE V Neg(V x) { return {hn::Neg(x.a), hn::Neg(x.b)}; }
HWY_INLINE V Abs(V x) { return {hn::Abs(x.a), hn::Abs(x.b)}; }
HWY_INLINE V Sqrt(V x) { return {hn::Sqrt(x.a), hn::Sqrt(x.b)}; }
// Nearest integer (ties to even; std::round takes ties away from zero, but the times rounded here
// are within round-off of a whole number, never near a tie).
HWY_INLINE V Round(V x) { return {hn::Round(x.a), hn::Round(x.b)}; }
HWY_INLINE M Lt(V x, V y) { return {hn::Lt(x.a, y.a), hn::Lt(x.b, y.b)}; }
HWY_INLINE M Le(V x, V y) { return {hn::Le(x.a, y.a), hn::Le(x.b, y.b)}; }
HWY_INLINE M Gt(V x, V y) { return {hn::Gt(x.a, y.a), hn::Gt(x.b, y.b)}; }
HWY_INLINE M Ge(V x, V y) { return {hn::Ge(x.a, y.a), hn::Ge(x.b, y.b)}; }
HWY_INLINE M Ne(V x, V y) { return {hn::Ne(x.a, y.a), hn::Ne(x.b, y.b)}; }
HWY_INLINE M And(M x, M y) { return {hn::And(x.a, y.a), hn::And(x.b, y.b)}; }
HWY_INLINE M Or(M x, M y) { return {hn::Or(x.a, y.a), hn::Or(x.b, y.b)}; }
HWY_INLINE M Not(M x) { return {hn::Not(x.a), hn::Not(x.b)}; }
HWY_INLINE M AndNot(M x, M y) { return {hn::AndNot(x.a, y.a), hn::AndNot(x.b, y.b)}; }
HWY_INLINE V IfThenElse(M m, V x, V y) {
  return {hn::IfThenElse(m.a, x.a, y.a), hn::IfThenElse(m.b, x.b, y.b)};
}
HWY_INLINE V IfThenElseZero(M m, V x) {
  return {hn::IfThenElseZero(m.a, x.a), hn::IfThenElseZero(m.b, x.b)};
}
HWY_INLINE bool AllFalse(D d, M m) { return hn::AllFalse(d, hn::Or(m.a, m.b)); }
}  // namespace op

HWY_INLINE void sinCos(D d, V x, V* s, V* c) {
  sinCos1(d, x.a, &s->a, &c->a);
  sinCos1(d, x.b, &s->b, &c->b);
}
HWY_INLINE V atan2(D d, V y, V x) { return {atan2_1(d, y.a, x.a), atan2_1(d, y.b, x.b)}; }

// ArmTrig: sin and cos of θ1, θ2 and θ1 + θ2.
struct Trig {
  V s1, c1, s2, c2, s12, c12;
};
HWY_INLINE Trig fromParts(V s1, V c1, V s2, V c2) {
  return {s1, c1, s2, c2, s1 * c2 + c1 * s2, c1 * c2 - s1 * s2};
}

// ArmTrig::shifted: the trigonometry of θ + dθ by angle addition, sin and cos of a small dθ
// (|dθ| < 0.01) from their Taylor series, larger ones from sin and cos.
HWY_INLINE void smallSinCos(D d, V x, M active, V* s, V* c) {
  const V one = op::Set(d, 1.0);
  const V x2 = x * x;
  *s = x * (one - x2 * op::Set(d, 1.0 / 6.0) *
                      (one - x2 * op::Set(d, 1.0 / 20.0) * (one - x2 * op::Set(d, 1.0 / 42.0))));
  *c = one -
       x2 * op::Set(d, 0.5) *
           (one - x2 * op::Set(d, 1.0 / 12.0) *
                      (one - x2 * op::Set(d, 1.0 / 30.0) * (one - x2 * op::Set(d, 1.0 / 56.0))));
  const M big = op::Not(op::Lt(op::Abs(x), op::Set(d, 1e-2)));
  if (HWY_LIKELY(op::AllFalse(d, op::And(active, big)))) return;
  V sb, cb;
  sinCos(d, x, &sb, &cb);
  *s = op::IfThenElse(big, sb, *s);
  *c = op::IfThenElse(big, cb, *c);
}
HWY_INLINE Trig shifted(D d, const Trig& t, V dq1, V dq2, M active) {
  V sd1, cd1, sd2, cd2;
  smallSinCos(d, dq1, active, &sd1, &cd1);
  smallSinCos(d, dq2, active, &sd2, &cd2);
  return fromParts(t.s1 * cd1 + t.c1 * sd1, t.c1 * cd1 - t.s1 * sd1, t.s2 * cd2 + t.c2 * sd2,
                   t.c2 * cd2 - t.s2 * sd2);
}

struct Vec2 {
  V x, y;
};
struct Mat2 {
  V a00, a01, a10, a11;
};
HWY_INLINE Vec2 mul(const Mat2& m, const Vec2& v) {
  return {m.a00 * v.x + m.a01 * v.y, m.a10 * v.x + m.a11 * v.y};
}
HWY_INLINE Vec2 solve2(D d, const Mat2& a, const Vec2& b) {
  const V inv_det = op::Set(d, 1.0) / (a.a00 * a.a11 - a.a01 * a.a10);
  return {(a.a11 * b.x - a.a01 * b.y) * inv_det, (a.a00 * b.y - a.a10 * b.x) * inv_det};
}

// The parameters of one vector of lanes.
struct Params {
  V l1, l2, m1, m2, g, kp, kv;
  V wx, wy, n1, n2, ke, be;
  M wall_on;
};

HWY_INLINE Vec2 forwardKinematics(const Params& p, const Trig& t) {
  return {p.l1 * t.c1 + p.l2 * t.c12, p.l1 * t.s1 + p.l2 * t.s12};
}
HWY_INLINE Mat2 jacobian(const Params& p, const Trig& t) {
  return {op::Neg(p.l1) * t.s1 - p.l2 * t.s12, op::Neg(p.l2) * t.s12, p.l1 * t.c1 + p.l2 * t.c12,
          p.l2 * t.c12};
}
HWY_INLINE Mat2 massMatrix(const Params& p, const Trig& t) {
  const V m2l2l2 = p.m2 * p.l2 * p.l2;
  const V m2l1l2c2 = p.m2 * p.l1 * p.l2 * t.c2;
  const V off = m2l2l2 + m2l1l2c2;
  return {(p.m1 + p.m2) * p.l1 * p.l1 + m2l2l2 + (m2l1l2c2 + m2l1l2c2), off, off, m2l2l2};
}
HWY_INLINE Vec2 coriolis(const Params& p, const Trig& t, const Vec2& qd) {
  const V h = p.m2 * p.l1 * p.l2 * t.s2;
  return {op::Neg(h) * ((qd.x + qd.x) * qd.y + qd.y * qd.y), h * qd.x * qd.x};
}
HWY_INLINE Vec2 gravityTorque(const Params& p, const Trig& t) {
  const V g2 = p.m2 * p.g * p.l2 * t.c12;
  return {(p.m1 + p.m2) * p.g * p.l1 * t.c1 + g2, g2};
}

// wallContact: penetration δ, contact and the force f of the arm on its surroundings.
struct Contact {
  V pen, f1, f2;
  M contact;
};
HWY_INLINE Contact wallContact(D d, const Params& p, const Vec2& x, const Vec2& xd) {
  const V zero = op::Zero(d);
  Contact c;
  c.pen = op::IfThenElseZero(p.wall_on, op::Neg(p.n1 * (x.x - p.wx) + p.n2 * (x.y - p.wy)));
  const V rate = op::Neg(p.n1 * xd.x + p.n2 * xd.y);
  c.contact = op::And(p.wall_on, op::Gt(c.pen, zero));
  const V spring = p.ke * c.pen + p.be * rate;
  const V push = op::IfThenElse(op::Lt(zero, spring), spring, zero);  // std::max(0, spring)
  // EndEffectorForces::total(): the wall's force plus the (zero) perturbation, which turns the
  // −0 of −n·push along a zero normal component into +0 exactly as the scalar sum does.
  c.f1 = op::IfThenElseZero(c.contact, op::Neg(p.n1) * push) + zero;
  c.f2 = op::IfThenElseZero(c.contact, op::Neg(p.n2) * push) + zero;
  return c;
}

// forwardDynamics: θ̈ = M⁻¹ (u − Jᵀ f − C − G), f the wall's force at this stage; *contact says
// where the stage touched the wall.
HWY_INLINE Vec2 forwardDynamics(D d, const Params& p, const Trig& t, const Vec2& qd, const Vec2& u,
                                M* contact) {
  const Mat2 J = jacobian(p, t);
  const Contact c = wallContact(d, p, forwardKinematics(p, t), mul(J, qd));
  *contact = c.contact;
  const Vec2 C = coriolis(p, t, qd), G = gravityTorque(p, t);
  const Vec2 tau = {u.x - (J.a00 * c.f1 + J.a10 * c.f2) - C.x - G.x,
                    u.y - (J.a01 * c.f1 + J.a11 * c.f2) - C.y - G.y};
  return solve2(d, massMatrix(p, t), tau);
}

// wrapAngle per lane, for the rare vector with an angle error outside (−π, π].
HWY_INLINE V1 wrap1(D d, V1 a) {
  HWY_ALIGN double as[kMaxVectorLanes];
  hn::Store(a, d, as);
  for (size_t i = 0; i < hn::Lanes(d); ++i) as[i] = wrapAngle(as[i]);
  return hn::Load(d, as);
}
HWY_INLINE V wrap(D d, V a, M active) {
  const M inside = op::And(op::Gt(a, op::Set(d, -M_PI)), op::Le(a, op::Set(d, M_PI)));
  if (HWY_LIKELY(op::AllFalse(d, op::AndNot(inside, active)))) return a;
  return {wrap1(d, a.a), wrap1(d, a.b)};
}

// Lanes [i, i + 2 Lanes): the pair of vectors at i.
HWY_INLINE V load(const LaneArrays& a, Field f, size_t i) {
  const D d;
  return {hn::Load(d, a[f] + i), hn::Load(d, a[f] + i + hn::Lanes(d))};
}
HWY_INLINE M flag(const LaneArrays& a, Field f, size_t i) {
  return op::Ne(load(a, f, i), op::Zero(D()));
}
// keep_old: nullptr when every lane takes the new value (the usual case: no idle lane).
HWY_INLINE void store(LaneArrays& a, Field f, size_t i, const M* keep_old, V v) {
  const D d;
  double* p = a[f] + i;
  double* q = p + hn::Lanes(d);
  if (keep_old) {
    v.a = hn::IfThenElse(keep_old->a, hn::Load(d, p), v.a);
    v.b = hn::IfThenElse(keep_old->b, hn::Load(d, q), v.b);
  }
  hn::Store(v.a, d, p);
  hn::Store(v.b, d, q);
}

// Lanes [i, i + 2 Lanes): Simulator::step (plant, filter update, k + 1) for active lanes that are
// not fresh, then Simulator::evaluate for every active lane. Returns whether any active lane is
// suspect.
HWY_INLINE bool stepVector(LaneArrays& a, size_t i) {
  const D d;
  const M active = flag(a, kActive, i);
  if (op::AllFalse(d, active)) return false;
  const M fresh = flag(a, kFresh, i);
  const M advance = op::AndNot(fresh, active);
  const M idle = op::Not(active);
  Params p;
  p.l1 = load(a, kL1, i), p.l2 = load(a, kL2, i), p.m1 = load(a, kM1, i), p.m2 = load(a, kM2, i);
  p.g = load(a, kG, i), p.kp = load(a, kKp, i), p.kv = load(a, kKv, i);
  p.wx = load(a, kWx, i), p.wy = load(a, kWy, i), p.n1 = load(a, kN1, i), p.n2 = load(a, kN2, i);
  p.ke = load(a, kKe, i), p.be = load(a, kBe, i), p.wall_on = flag(a, kWallOn, i);
  const M imp_on = flag(a, kImpOn, i);
  const V h = load(a, kH, i);

  Vec2 q = {load(a, kQ1, i), load(a, kQ2, i)}, qd = {load(a, kQd1, i), load(a, kQd2, i)};
  Vec2 e = {load(a, kE1, i), load(a, kE2, i)}, ed = {load(a, kEd1, i), load(a, kEd2, i)};
  V k = load(a, kK, i);
  Trig t;
  M stage_contact = op::Lt(op::Zero(d), op::Zero(d));  // none
  if (!op::AllFalse(d, advance)) {
    // 6. The plant over [t_k, t_k + h] with u_k held: RK4 (AnalyticPlant::advance).
    const Vec2 u = {load(a, kU1, i), load(a, kU2, i)};
    const Trig t0 = fromParts(load(a, kS1, i), load(a, kC1, i), load(a, kS2, i), load(a, kC2, i));
    const V hh = load(a, kHalfH, i);                     // 0.5 * h, from the loader
    const Vec2 a1 = {load(a, kA1, i), load(a, kA2, i)};  // forwardDynamics(d, p, t0, qd, u)
    const Vec2 v2 = {qd.x + hh * a1.x, qd.y + hh * a1.y};
    M c2, c3, c4;
    const Vec2 a2 =
        forwardDynamics(d, p, shifted(d, t0, hh * qd.x, hh * qd.y, advance), v2, u, &c2);
    const Vec2 v3 = {qd.x + hh * a2.x, qd.y + hh * a2.y};
    const Vec2 a3 =
        forwardDynamics(d, p, shifted(d, t0, hh * v2.x, hh * v2.y, advance), v3, u, &c3);
    const Vec2 v4 = {qd.x + h * a3.x, qd.y + h * a3.y};
    const Vec2 a4 = forwardDynamics(d, p, shifted(d, t0, h * v3.x, h * v3.y, advance), v4, u, &c4);
    stage_contact = op::And(advance, op::Or(c2, op::Or(c3, c4)));
    const V h6 = load(a, kSixthH, i);  // h / 6.0, from the loader
    const V two = op::Set(d, 2.0);
    const Vec2 q1 = {q.x + h6 * (qd.x + two * v2.x + two * v3.x + v4.x),
                     q.y + h6 * (qd.y + two * v2.y + two * v3.y + v4.y)};
    const Vec2 qd1 = {qd.x + h6 * (a1.x + two * a2.x + two * a3.x + a4.x),
                      qd.y + h6 * (a1.y + two * a2.y + two * a3.y + a4.y)};
    // 7. The filter's semi-implicit Euler update.
    const M upd = op::And(advance, imp_on);
    const Vec2 ed1 = {ed.x + h * load(a, kEdd1, i), ed.y + h * load(a, kEdd2, i)};
    const Vec2 e1 = {e.x + h * ed1.x, e.y + h * ed1.y};
    q = {op::IfThenElse(advance, q1.x, q.x), op::IfThenElse(advance, q1.y, q.y)};
    qd = {op::IfThenElse(advance, qd1.x, qd.x), op::IfThenElse(advance, qd1.y, qd.y)};
    ed = {op::IfThenElse(upd, ed1.x, ed.x), op::IfThenElse(upd, ed1.y, ed.y)};
    e = {op::IfThenElse(upd, e1.x, e.x), op::IfThenElse(upd, e1.y, e.y)};
    k = op::IfThenElse(advance, k + op::Set(d, 1.0), k);
  }
  // Simulator::evaluate. 1. Sensors at t_k.
  // t_k on h's decimal grid, as Simulator::evaluate (onDecimalGrid): round(k h 10^d) / 10^d.
  const V raw_time = k * h, scale = load(a, kTScale, i);
  const V scaled = raw_time * scale;
  const M on_grid = op::And(op::Gt(scale, op::Zero(d)), op::Lt(op::Abs(scaled), op::Set(d, 1e15)));
  const V time = op::IfThenElse(on_grid, op::Round(scaled) / scale, raw_time);
  sinCos(d, q.x, &t.s1, &t.c1);
  sinCos(d, q.y, &t.s2, &t.c2);
  t = fromParts(t.s1, t.c1, t.s2, t.c2);
  const Vec2 x = forwardKinematics(p, t);
  const Mat2 J = jacobian(p, t);
  const Contact c = wallContact(d, p, x, mul(J, qd));
  // 2. ë_k from the filter equation (zero when the filter is off).
  const Vec2 edd = {
      op::IfThenElseZero(
          imp_on, (c.f1 - load(a, kDt1, i) * ed.x - load(a, kKt1, i) * e.x) / load(a, kMt1, i)),
      op::IfThenElseZero(
          imp_on, (c.f2 - load(a, kDt2, i) * ed.y - load(a, kKt2, i) * e.y) / load(a, kMt2, i))};
  // 3. Pd from the trajectory, Pr = Pd − e.
  Vec2 pd, vd, ad;
  {
    const V dur = load(a, kTDur, i);
    const V zero = op::Zero(d);
    const M at_end = op::Or(op::Le(dur, zero), op::Ge(time, dur));
    // Only t < 0 is before the start: at t = 0 the motion has begun (trajectory.cpp).
    const M at_start = op::AndNot(at_end, op::Lt(time, zero));
    const M moving = op::Not(op::Or(at_end, at_start));
    const V tv1 = load(a, kTv1, i), tv2 = load(a, kTv2, i);
    const V ta1 = load(a, kTa1, i), ta2 = load(a, kTa2, i);
    pd = {
        op::IfThenElse(at_end, load(a, kTb1, i), op::IfThenElse(at_start, ta1, ta1 + tv1 * time)),
        op::IfThenElse(at_end, load(a, kTb2, i), op::IfThenElse(at_start, ta2, ta2 + tv2 * time))};
    vd = {op::IfThenElseZero(moving, tv1), op::IfThenElseZero(moving, tv2)};
    ad = {zero, zero};
    const M circle = op::And(active, flag(a, kCircle, i));
    if (!op::AllFalse(d, circle)) {
      const V w = load(a, kOmega, i), r = load(a, kRadius, i);
      V s, co;
      sinCos(d, w * time + load(a, kPhase, i), &s, &co);
      const V rw = r * w, rww = op::Neg(r) * w * w;
      pd = {op::IfThenElse(circle, load(a, kCx, i) + r * co, pd.x),
            op::IfThenElse(circle, load(a, kCy, i) + r * s, pd.y)};
      vd = {op::IfThenElse(circle, rw * op::Neg(s), vd.x), op::IfThenElse(circle, rw * co, vd.y)};
      ad = {op::IfThenElseZero(circle, rww * co), op::IfThenElseZero(circle, rww * s)};
    }
  }
  const Vec2 pr = {pd.x - e.x, pd.y - e.y};
  Vec2 vr = {vd.x - ed.x, vd.y - ed.y}, ar = {ad.x - edd.x, ad.y - edd.y};
  // 4. Inverse kinematics with the reach clamp (clampToReach, ikAngles, inverseKinematics).
  Vec2 pc = pr;
  const V rmax = load(a, kRMax, i), rmin = load(a, kRMin, i);
  const V r = op::Sqrt(pc.x * pc.x + pc.y * pc.y);
  const M beyond = op::Gt(r, rmax);
  const M out_of_reach = op::Or(beyond, op::Lt(r, rmin));
  if (!op::AllFalse(d, out_of_reach)) {  // the clamp and its radial direction, where needed
    const M tiny = op::Lt(r, op::Set(d, 1e-12));
    const Vec2 radial = {op::IfThenElse(tiny, op::Set(d, 1.0), pc.x / r),
                         op::IfThenElseZero(op::Not(tiny), pc.y / r)};
    const V limit = op::IfThenElse(beyond, rmax, rmin);
    pc = {op::IfThenElse(out_of_reach, limit * radial.x, pc.x),
          op::IfThenElse(out_of_reach, limit * radial.y, pc.y)};
    const V rv = radial.x * vr.x + radial.y * vr.y;
    const V ra = radial.x * ar.x + radial.y * ar.y;
    vr = {op::IfThenElse(out_of_reach, vr.x - rv * radial.x, vr.x),
          op::IfThenElse(out_of_reach, vr.y - rv * radial.y, vr.y)};
    ar = {op::IfThenElse(out_of_reach, ar.x - ra * radial.x, ar.x),
          op::IfThenElse(out_of_reach, ar.y - ra * radial.y, ar.y)};
  }
  Vec2 q_ref, qd_ref, qdd_ref;
  {
    const V one = op::Set(d, 1.0), minus_one = op::Set(d, -1.0);
    const V r2 = pc.x * pc.x + pc.y * pc.y;
    V D = (r2 - p.l1 * p.l1 - p.l2 * p.l2) / (op::Set(d, 2.0) * p.l1 * p.l2);
    D = op::IfThenElse(op::Lt(D, minus_one), minus_one, op::IfThenElse(op::Lt(one, D), one, D));
    const V s2 = op::Sqrt(one - D * D);
    const V k1 = p.l1 + p.l2 * D, k2 = p.l2 * s2;
    q_ref = {atan2(d, pc.y, pc.x) - atan2(d, k2, k1), atan2(d, s2, D)};
    const Trig rt = fromParts((pc.y * k1 - pc.x * k2) / r2, (pc.x * k1 + pc.y * k2) / r2, s2, D);
    const Mat2 J = jacobian(p, rt);
    qd_ref = solve2(d, J, vr);
    const V w1 = qd_ref.x, w12 = qd_ref.x + qd_ref.y;
    const Mat2 Jd = {op::Neg(p.l1) * rt.c1 * w1 - p.l2 * rt.c12 * w12, op::Neg(p.l2) * rt.c12 * w12,
                     op::Neg(p.l1) * rt.s1 * w1 - p.l2 * rt.s12 * w12,
                     op::Neg(p.l2) * rt.s12 * w12};
    const Vec2 jdq = mul(Jd, qd_ref);
    qdd_ref = solve2(d, J, {ar.x - jdq.x, ar.y - jdq.y});
  }
  // 5. Computed torque, the joint error wrapped to (−π, π].
  const Vec2 err = {wrap(d, q_ref.x - q.x, active), wrap(d, q_ref.y - q.y, active)};
  const Vec2 acc = {qdd_ref.x + p.kv * (qd_ref.x - qd.x) + p.kp * err.x,
                    qdd_ref.y + p.kv * (qd_ref.y - qd.y) + p.kp * err.y};
  const Mat2 Mq = massMatrix(p, t);
  const Vec2 Ma = mul(Mq, acc);
  const Vec2 C = coriolis(p, t, qd), G = gravityTorque(p, t);
  const Vec2 u = {Ma.x + C.x + G.x, Ma.y + C.y + G.y};
  // The next step's first RK4 stage, forwardDynamics at this state with u held, from the same
  // J, f, C, G and M (the trigonometry the advance would rebuild from kS1..kC2 is this t).
  const Vec2 a1 = solve2(d, Mq,
                         {u.x - (J.a00 * c.f1 + J.a10 * c.f2) - C.x - G.x,
                          u.y - (J.a01 * c.f1 + J.a11 * c.f2) - C.y - G.y});

  // Whether Simulator::checkDivergence could object: the lane's scalar check decides.
  const V inf = op::Set(d, HUGE_VAL);
  const V vmax_qd = op::Set(d, 1e4), vmax_e = op::Set(d, 1e3);
  const M fine =
      op::And(op::And(op::And(op::Lt(op::Abs(q.x), inf), op::Lt(op::Abs(q.y), inf)),
                      op::And(op::Le(op::Abs(qd.x), vmax_qd), op::Le(op::Abs(qd.y), vmax_qd))),
              op::And(op::And(op::Le(op::Abs(e.x), vmax_e), op::Le(op::Abs(e.y), vmax_e)),
                      op::And(op::And(op::Lt(op::Abs(u.x), inf), op::Lt(op::Abs(u.y), inf)),
                              op::And(op::Lt(op::Abs(c.f1), inf), op::Lt(op::Abs(c.f2), inf)))));

  const M* keep = op::AllFalse(d, idle) ? nullptr : &idle;  // idle lanes keep their fields
  const V one = op::Set(d, 1.0);
  store(a, kQ1, i, keep, q.x), store(a, kQ2, i, keep, q.y);
  store(a, kQd1, i, keep, qd.x), store(a, kQd2, i, keep, qd.y);
  store(a, kE1, i, keep, e.x), store(a, kE2, i, keep, e.y);
  store(a, kEd1, i, keep, ed.x), store(a, kEd2, i, keep, ed.y);
  store(a, kK, i, keep, k);
  store(a, kS1, i, keep, t.s1), store(a, kC1, i, keep, t.c1);
  store(a, kS2, i, keep, t.s2), store(a, kC2, i, keep, t.c2);
  store(a, kEdd1, i, keep, edd.x), store(a, kEdd2, i, keep, edd.y);
  store(a, kU1, i, keep, u.x), store(a, kU2, i, keep, u.y);
  store(a, kA1, i, keep, a1.x), store(a, kA2, i, keep, a1.y);
  store(a, kX1, i, keep, x.x), store(a, kX2, i, keep, x.y);
  store(a, kPd1, i, keep, pd.x), store(a, kPd2, i, keep, pd.y);
  store(a, kPr1, i, keep, pr.x), store(a, kPr2, i, keep, pr.y);
  store(a, kF1, i, keep, c.f1), store(a, kF2, i, keep, c.f2);
  store(a, kPen, i, keep, c.pen);
  store(a, kContact, i, keep, op::IfThenElseZero(c.contact, one));
  store(a, kStageContact, i, keep, op::IfThenElseZero(stage_contact, one));
  store(a, kOutOfReach, i, keep, op::IfThenElseZero(out_of_reach, one));
  store(a, kSuspect, i, keep, op::IfThenElseZero(op::Not(fine), one));
  store(a, kTime, i, keep, time);
  store(a, kFresh, i, keep, op::Zero(d));
  return !op::AllFalse(d, op::AndNot(fine, active));
}

bool StepLanes(LaneArrays& a) {
  const size_t n = 2 * hn::Lanes(D());  // a pair of vectors
  bool suspect = false;
  for (size_t i = 0; i < a.lanes(); i += n) suspect |= stepVector(a, i);
  return suspect;
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace implab::batch::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace implab::batch {
HWY_EXPORT(StepLanes);
HWY_EXPORT(TargetName);
bool stepLanes(LaneArrays& a) { return HWY_DYNAMIC_DISPATCH(StepLanes)(a); }
const char* laneTargetName() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

namespace {
// The targets compiled in and supported by the CPU, taken once before any is forced.
const std::vector<int64_t>& supportedTargets() {
  static const std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  return targets;
}
}  // namespace

std::vector<std::string> laneTargets() {
  std::vector<std::string> names;
  for (int64_t target : supportedTargets()) names.push_back(hwy::TargetName(target));
  return names;
}

bool forceLaneTarget(const std::string& name) {
  supportedTargets();
  if (name.empty()) {
    hwy::SetSupportedTargetsForTest(0);
    return true;
  }
  for (int64_t target : supportedTargets()) {
    if (name == hwy::TargetName(target)) {
      hwy::SetSupportedTargetsForTest(target);
      return true;
    }
  }
  return false;
}
}  // namespace implab::batch
#endif
