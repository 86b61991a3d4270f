#include "implab/reproducible_math.h"

#include <sleef.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// Not under Clang, like the batch kernel's vector calls (lane_kernel.cpp).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#define IMPLAB_ATAN2_AVX 1
// sleef.h declares its AVX functions only where the whole file is compiled for AVX.
#if !defined(__AVX__)
extern "C" __m256d Sleef_cinz_atan2d4_u35avx(__m256d, __m256d);
#endif
#endif

namespace implab {

void reproducibleSinCos(double x, double* s, double* c) {
  const Sleef_double_2 sc = Sleef_cinz_sincosd1_u35purec(x);
  *s = sc.x;
  *c = sc.y;
}

double reproducibleAtan2(double y, double x) { return Sleef_cinz_atan2d1_u35purec(y, x); }

// Two arguments in one call of SLEEF's two-lane SSE2 function, which costs about what one scalar
// call does; SLEEF's deterministic functions give the same bits at every width.
#if defined(__SSE2__)
void reproducibleSinCos2(double x0, double x1, double* s0, double* c0, double* s1, double* c1) {
  const Sleef___m128d_2 r = Sleef_cinz_sincosd2_u35sse2(_mm_set_pd(x1, x0));
  *s0 = _mm_cvtsd_f64(r.x);
  *s1 = _mm_cvtsd_f64(_mm_unpackhi_pd(r.x, r.x));
  *c0 = _mm_cvtsd_f64(r.y);
  *c1 = _mm_cvtsd_f64(_mm_unpackhi_pd(r.y, r.y));
}

void reproducibleAtan2x2(double y0, double x0, double y1, double x1, double* r0, double* r1) {
  const __m128d r = Sleef_cinz_atan2d2_u35sse2(_mm_set_pd(y1, y0), _mm_set_pd(x1, x0));
  *r0 = _mm_cvtsd_f64(r);
  *r1 = _mm_cvtsd_f64(_mm_unpackhi_pd(r, r));
}
#else
void reproducibleSinCos2(double x0, double x1, double* s0, double* c0, double* s1, double* c1) {
  reproducibleSinCos(x0, s0, c0);
  reproducibleSinCos(x1, s1, c1);
}

void reproducibleAtan2x2(double y0, double x0, double y1, double x1, double* r0, double* r1) {
  *r0 = reproducibleAtan2(y0, x0);
  *r1 = reproducibleAtan2(y1, x1);
}
#endif

#if IMPLAB_ATAN2_AVX
namespace {
[[gnu::target("avx")]] void atan2x3Avx(const double (&y)[3], const double (&x)[3], double (&r)[3]) {
  alignas(32) double out[4];
  _mm256_store_pd(out, Sleef_cinz_atan2d4_u35avx(_mm256_set_pd(0.0, y[2], y[1], y[0]),
                                                 _mm256_set_pd(1.0, x[2], x[1], x[0])));
  r[0] = out[0], r[1] = out[1], r[2] = out[2];
}
bool haveAvx() {
  static const bool have = (__builtin_cpu_init(), __builtin_cpu_supports("avx"));
  return have;
}
}  // namespace
#endif

void reproducibleAtan2x3(const double (&y)[3], const double (&x)[3], double (&r)[3]) {
#if IMPLAB_ATAN2_AVX
  if (haveAvx()) return atan2x3Avx(y, x, r);
#endif
  reproducibleAtan2x2(y[0], x[0], y[1], x[1], &r[0], &r[1]);
  r[2] = reproducibleAtan2(y[2], x[2]);
}

}  // namespace implab
