// Where theory draws a line across a sweep's map: the boundaries of a scenario's stability
// figures (stability.h) over two swept parameters, found as zero contours on a fine grid.
//
//   in-contact ζ = 1      ζc = (Dt+Be) / (2 √(Mt (Kt+Ke))) along the wall's normal: below the
//                         line the impact rings, above it the contact mode is overdamped
//   inner radius = 1      the sampled inner loop's spectral radius (computed_torque.h): beyond
//                         it a scenario is refused
//
// Each field is evaluated at the grid's nodes with the base scenario's other values held; a
// boundary is where the field changes sign, placed by linear interpolation along the cell edge
// (marching squares). Keys that do not enter a figure give no line (the field has one sign).
#pragma once

#include <string>
#include <vector>

#include "implab/scenario.h"

namespace implab {

// A sampled scalar field over a grid: value(ix, iy) = values[iy * xs.size() + ix].
struct GridField {
  std::vector<double> xs, ys;  // node coordinates, increasing
  std::vector<double> values;  // NaN where the scenario is not valid there
};

// One straight piece of a contour, in the axes' own units.
struct ContourSegment {
  double x0, y0, x1, y1;
};

// The zero contour of a field (cells with a NaN corner are skipped). With log_x / log_y the
// crossing is interpolated in the logarithm of that coordinate, as the map draws it.
std::vector<ContourSegment> zeroContour(const GridField& field, bool log_x = false,
                                        bool log_y = false);

struct TheoryBoundary {
  std::string name;  // "in-contact ζ = 1", "inner-loop radius = 1"
  std::vector<ContourSegment> segments;
};

// The boundaries over xs × ys of keys x_key, y_key (numeric keys; per-axis keys set both axes),
// from the base scenario. Empty segments for a boundary that does not cross the region.
std::vector<TheoryBoundary> theoryBoundaries(const Scenario& base, const std::string& x_key,
                                             const std::vector<double>& xs,
                                             const std::string& y_key,
                                             const std::vector<double>& ys, bool log_x, bool log_y);

}  // namespace implab
