#include "implab/impedance_filter.h"

namespace implab {

Eigen::Vector2d impedanceAccel(const ImpedanceParams& p, const ImpedanceState& s,
                               const Eigen::Vector2d& f) {
  if (!p.enabled) return Eigen::Vector2d::Zero();
  return ((f - p.dt.cwiseProduct(s.ed) - p.kt.cwiseProduct(s.e)).array() / p.mt.array()).matrix();
}

ImpedanceState impedanceAdvance(const ImpedanceState& s, const Eigen::Vector2d& edd, double h) {
  ImpedanceState next;
  next.ed = s.ed + h * edd;
  next.e = s.e + h * next.ed;
  return next;
}

}  // namespace implab
