#include "implab/stability_map.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "implab/stability.h"

namespace implab {

namespace {
constexpr int kFineNodes = 121;  // per axis: a boundary is placed to about 1% of the range

double coord(double v, bool log) { return log ? std::log(v) : v; }
double uncoord(double c, bool log) { return log ? std::exp(c) : c; }

// Nodes spanning the map's extent, [lo, hi] and half a grid cell beyond each end, evenly in the
// coordinate the map draws.
std::vector<double> fineNodes(const std::vector<double>& values, bool log) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo) || (log && lo <= 0.0)) return {};
  const double half = 0.5 * (coord(hi, log) - coord(lo, log)) / double(values.size() - 1);
  const double a = coord(lo, log) - half, b = coord(hi, log) + half;
  std::vector<double> out(kFineNodes);
  for (int i = 0; i < kFineNodes; ++i) out[i] = uncoord(a + (b - a) * i / (kFineNodes - 1), log);
  return out;
}
}  // namespace

std::vector<ContourSegment> zeroContour(const GridField& f, bool log_x, bool log_y) {
  std::vector<ContourSegment> out;
  const size_t nx = f.xs.size(), ny = f.ys.size();
  if (nx < 2 || ny < 2 || f.values.size() != nx * ny) return out;
  auto at = [&](size_t ix, size_t iy) { return f.values[iy * nx + ix]; };
  // The point where the field crosses zero on the edge from node a to node b.
  auto cross = [&](double xa, double ya, double va, double xb, double yb, double vb) {
    const double s = va / (va - vb);
    const double cx = coord(xa, log_x) + s * (coord(xb, log_x) - coord(xa, log_x));
    const double cy = coord(ya, log_y) + s * (coord(yb, log_y) - coord(ya, log_y));
    return std::pair<double, double>(uncoord(cx, log_x), uncoord(cy, log_y));
  };
  for (size_t iy = 0; iy + 1 < ny; ++iy) {
    for (size_t ix = 0; ix + 1 < nx; ++ix) {
      // Corners counter-clockwise from the lower left; edges 0..3 follow them.
      const double x[4] = {f.xs[ix], f.xs[ix + 1], f.xs[ix + 1], f.xs[ix]};
      const double y[4] = {f.ys[iy], f.ys[iy], f.ys[iy + 1], f.ys[iy + 1]};
      const double v[4] = {at(ix, iy), at(ix + 1, iy), at(ix + 1, iy + 1), at(ix, iy + 1)};
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
          !std::isfinite(v[3]))
        continue;
      std::vector<std::pair<double, double>> pts;
      for (int e = 0; e < 4; ++e) {
        const int a = e, b = (e + 1) % 4;
        if ((v[a] < 0.0) != (v[b] < 0.0)) pts.push_back(cross(x[a], y[a], v[a], x[b], y[b], v[b]));
      }
      if (pts.size() == 2) {
        out.push_back({pts[0].first, pts[0].second, pts[1].first, pts[1].second});
      } else if (pts.size() == 4) {
        // A saddle: corners 0 and 2 share a sign, 1 and 3 the other. The centre's sign says
        // which pair is joined through the middle; the lines cut off the other two corners.
        const double centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
        const bool through02 = (centre < 0.0) == (v[0] < 0.0);
        // Around corner 1: edges 0, 1; corner 3: edges 2, 3; corner 0: edges 3, 0; corner 2: 1, 2.
        const int p[4] = {through02 ? 0 : 3, through02 ? 1 : 0, through02 ? 2 : 1,
                          through02 ? 3 : 2};
        out.push_back({pts[p[0]].first, pts[p[0]].second, pts[p[1]].first, pts[p[1]].second});
        out.push_back({pts[p[2]].first, pts[p[2]].second, pts[p[3]].first, pts[p[3]].second});
      }
    }
  }
  return out;
}

std::vector<TheoryBoundary> theoryBoundaries(const Scenario& base, const std::string& x_key,
                                             const std::vector<double>& xs,
                                             const std::string& y_key,
                                             const std::vector<double>& ys, bool log_x,
                                             bool log_y) {
  GridField zeta, radius;
  zeta.xs = radius.xs = fineNodes(xs, log_x);
  zeta.ys = radius.ys = fineNodes(ys, log_y);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double y : zeta.ys) {
    for (double x : zeta.xs) {
      double z = nan, r = nan;
      try {
        Scenario sc = base;
        setParameter(sc, x_key, x);
        setParameter(sc, y_key, y);
        const StabilityReport rep = analyzeStability(sc);
        // The contact mode exists only with the filter on and a wall to touch.
        if (sc.impedance.enabled && sc.wall.enabled) z = rep.contact.zeta - 1.0;
        r = rep.inner_radius - 1.0;
      } catch (const ScenarioError&) {
        // Outside a key's range: no value there, the contour skips the cell.
      }
      zeta.values.push_back(z);
      radius.values.push_back(r);
    }
  }
  return {{"in-contact ζ = 1", zeroContour(zeta, log_x, log_y)},
          {"inner-loop radius = 1", zeroContour(radius, log_x, log_y)}};
}

}  // namespace implab
