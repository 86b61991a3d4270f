// A sweep's map: one metric over two swept parameters as a heatmap (a QImage-backed grid of
// cells, Qt Charts has none), or over one parameter as a line. Colours are viridis (sequential,
// colour-blind safe) with a colour bar in the metric's unit; a diverged run is a black cell with a
// white cross, a refused one a grey hatched cell, an ok run without a value (never settled, no
// contact) a white cell with a dot, each named in the legend with its count. Log axes where the
// grid was log. Overlays: the base scenario's point (ring), the live point (cross), and the
// theory's boundaries (stability_map.h) as dashed lines.
//
// The same painting serves the widget, its PNG/SVG export and `impedance-lab-cli sweep --plot`.
#pragma once

#include <QImage>
#include <QString>
#include <QWidget>
#include <optional>
#include <vector>

#include "implab/metrics.h"
#include "implab/stability_map.h"
#include "implab/sweep.h"

namespace implab::ui {

struct MapAxis {
  QString key;                 // e.g. "impedance.kt"
  QString unit;                // e.g. "N/m"
  std::vector<double> values;  // the grid's values, in run order along this axis
  bool log = false;            // log-spaced grid: drawn on a log axis
};

class SweepMapView : public QWidget {
  Q_OBJECT
 public:
  explicit SweepMapView(QWidget* parent = nullptr);

  // A new map: x (fastest) and y; y.values empty for a one-key sweep (a line plot). Clears cells.
  void setAxes(const MapAxis& x, const MapAxis& y);
  void setMetric(const QString& name, const QString& unit);
  // A run's result; value NaN when the metric is empty for it.
  void setCell(int ix, int iy, RunStatus status, double value);
  void clearCells();
  void setBasePoint(std::optional<QPointF> p);  // in axis units (x, y)
  void setLivePoint(std::optional<QPointF> p);
  void setBoundaries(std::vector<TheoryBoundary> b);
  void setTitle(const QString& title) { title_ = title, update(); }

  // Everything the widget shows, drawn into a painter over a rectangle (widget, PNG, SVG).
  void paintMap(QPainter& p, const QRectF& r) const;

  int cellsDone() const { return done_; }
  // The cell under a widget position, if any.
  std::optional<QPoint> cellAt(QPointF pos) const;
  QSize sizeHint() const override { return {440, 420}; }

 signals:
  void cellHovered(int ix, int iy);  // −1, −1 when leaving the map
  void cellClicked(int ix, int iy);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void leaveEvent(QEvent*) override;

 private:
  struct Cell {
    bool done = false;
    RunStatus status = RunStatus::kOk;
    double value = 0.0;
  };
  struct Layout {
    QRectF plot, bar, legend, title;
  };
  Layout layoutFor(const QRectF& r) const;
  int nx() const { return int(x_.values.size()); }
  int ny() const { return y_.values.empty() ? 1 : int(y_.values.size()); }
  bool oneKey() const { return y_.values.empty(); }
  void range(double* lo, double* hi) const;  // of the finite ok values
  QColor colourFor(double v, double lo, double hi) const;
  // Axis value → position in cells (0 .. n) along that axis, piecewise linear between centres.
  static double cellCoord(const MapAxis& a, double v);
  void rebuildImage() const;
  void paintHeatmap(QPainter& p, const Layout& l, double lo, double hi) const;
  void paintLine(QPainter& p, const Layout& l, double lo, double hi) const;
  void paintAxis(QPainter& p, const QRectF& plot, const MapAxis& a, bool horizontal) const;
  void paintColourBar(QPainter& p, const QRectF& bar, double lo, double hi) const;
  void paintLegend(QPainter& p, const QRectF& box) const;

  MapAxis x_, y_;
  QString metric_, unit_, title_;
  std::vector<Cell> cells_;
  int done_ = 0;
  std::optional<QPointF> base_, live_;
  std::vector<TheoryBoundary> boundaries_;
  mutable QImage image_;  // one pixel per cell, ok cells only
  mutable bool image_valid_ = false;
  std::optional<QPoint> hover_;
};

// A key's value in a scenario as one number (a per-axis key: its X value); NaN for a word.
double axisNumber(const Scenario& sc, const std::string& key);
// The map's axis of a sweep axis (numeric values only: a listed word has no place on an axis).
MapAxis mapAxisOf(const SweepAxis& a);
// Sets up a map for a grid sweep of one or two keys (the last varies fastest: X), with the base
// scenario's point and the theory's lines; rows may follow with setSweepRow.
void showSweep(SweepMapView& view, const SweepSpec& spec, const std::string& metric);
// One finished row into the map, coloured by `metric`.
void setSweepRow(SweepMapView& view, const SweepSpec& spec, const SweepRow& row,
                 const std::string& metric);

}  // namespace implab::ui
