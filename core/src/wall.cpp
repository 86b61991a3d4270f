#include "implab/wall.h"

#include <algorithm>
#include <cmath>

namespace implab {

Eigen::Vector2d wallNormal(double normal_deg) {
  const double quarter_turns = normal_deg / 90.0;
  if (quarter_turns == std::round(quarter_turns)) {
    const long k = ((static_cast<long>(quarter_turns) % 4) + 4) % 4;
    static const double kCos[4] = {1.0, 0.0, -1.0, 0.0};
    static const double kSin[4] = {0.0, 1.0, 0.0, -1.0};
    return {kCos[k], kSin[k]};
  }
  const double a = normal_deg * (M_PI / 180.0);
  return {std::cos(a), std::sin(a)};
}

WallContact wallContact(const WallParams& w, const Eigen::Vector2d& x, const Eigen::Vector2d& xd) {
  return wallContact(w, wallNormal(w.normal_deg), x, xd);
}

WallContact wallContact(const WallParams& w, const Eigen::Vector2d& n, const Eigen::Vector2d& x,
                        const Eigen::Vector2d& xd) {
  WallContact c;
  if (!w.enabled) return c;
  c.penetration = -n.dot(x - Eigen::Vector2d(w.x, w.y));
  c.penetration_rate = -n.dot(xd);
  if (c.penetration <= 0.0) return c;
  c.in_contact = true;
  const double push = std::max(0.0, w.ke * c.penetration + w.be * c.penetration_rate);
  c.force = -n * push;
  return c;
}

}  // namespace implab
