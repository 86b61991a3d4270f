// The transcendental functions of the simulation step (sin, cos, atan2), the same bits on every
// x86-64 CPU, scalar or SIMD: SLEEF's deterministic ("cinz": consistent, no FMA) functions, 1 ulp.
// The Simulator (through arm_model, inverse_kinematics and trajectory) and the batch engine's
// vector lanes both use them, so a run gives the same bits in either, whatever the SIMD width.
#pragma once

namespace implab {

void reproducibleSinCos(double x, double* s, double* c);  // sin x, cos x
double reproducibleAtan2(double y, double x);             // atan2(y, x) in [−π, π]
// The same for two arguments at once (one two-lane call: half the cost of two), the same bits.
void reproducibleSinCos2(double x0, double x1, double* s0, double* c0, double* s1, double* c1);
void reproducibleAtan2x2(double y0, double x0, double y1, double x1, double* r0, double* r1);
// Three at once: r[i] = reproducibleAtan2(y[i], x[i]), in one four-lane AVX call on CPUs that
// have AVX (checked once at run time), else a two-lane and a scalar call; the same bits.
void reproducibleAtan2x3(const double (&y)[3], const double (&x)[3], double (&r)[3]);

}  // namespace implab
