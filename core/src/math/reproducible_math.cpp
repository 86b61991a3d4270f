#include "implab/reproducible_math.h"

#include <sleef.h>

namespace implab {

void reproducibleSinCos(double x, double* s, double* c) {
  const Sleef_double_2 sc = Sleef_cinz_sincosd1_u35purec(x);
  *s = sc.x;
  *c = sc.y;
}

double reproducibleAtan2(double y, double x) { return Sleef_cinz_atan2d1_u35purec(y, x); }

}  // namespace implab
