// The XY path: the run in the plane, Y against X with equal scales (one metre is as many pixels
// across as up), so a slide along the wall and the reach clamp show at a glance.
//
// Drawn with QPainter: the end effector X, the desired point Pd and the modified point Pr as
// paths; the wall's face (the line through p_w perpendicular to its normal, the wall's side
// shaded); the reach circles |l1 − l2| and l1 + l2 around the base (the origin, MODEL.md).
// The view fits the paths (or, with "whole workspace", the outer reach circle as well).
//
// Samples arrive in batches (append) like the time plots'. A sample is kept when one of X, Pd,
// Pr has moved at least `spacing` from the last kept sample, so a resting arm adds nothing; the
// latest sample is always drawn, and a repaint is asked for only when a sample was kept. Past
// kMaxPoints the kept samples are thinned to every other one and the spacing doubled, so a frame's
// cost stays bounded whatever the run's length.
#pragma once

#include <QImage>
#include <QLineF>
#include <QList>
#include <QPointF>
#include <QWidget>
#include <array>
#include <vector>

#include "implab/scenario.h"
#include "implab/sim_runner.h"
#include "overlay_trace.h"
#include "view_transform.h"

class QCheckBox;

namespace implab::ui {

class XyPathPlot : public QWidget {
  Q_OBJECT
 public:
  enum class Track { kX = 0, kPd, kPr };
  static constexpr size_t kMaxPoints = 4000;
  static constexpr double kInitialSpacing = 1e-4;  // [m]

  explicit XyPathPlot(QWidget* parent = nullptr);

  void setScenario(const Scenario& sc);  // the wall and the arm
  void append(const std::vector<RunnerSample>& samples);
  void truncateAfter(double t);  // a branch at t: the samples after it go
  void clear();
  // Repaints when new data came in since the last call and the widget is shown (the frame).
  void refresh();
  void setDark(bool dark);
  void setWholeWorkspace(bool on);
  // The kept runs' end-effector paths, under the live paths in each run's colour and named in the
  // legend, as the time plots draw them; a run's check box shows or hides its path.
  void setKeptRuns(const std::vector<OverlayTrace>& runs);
  void setKeptVisible(int id, bool visible);
  QList<QPointF> keptPath(int id) const;  // as drawn [m]; empty when hidden or unknown

  // The plot drawn into any painter over a rectangle (the widget, PNG or SVG export), its text and
  // lines `scale` times their size on screen (a figure's charts beside it are drawn scaled).
  void renderTo(QPainter* painter, const QRectF& target, double scale = 1.0) const;

  // ---- What is drawn, in metres (for tests and the export) ----
  QList<QPointF> path(Track which) const;  // kept samples in time order, then the latest
  QList<double> pathTimes() const;         // their times [s]
  // The wall face as drawn: a segment of the line through p_w along the face, clipped to the
  // view (empty when the wall is off).
  QLineF wallFace() const;
  QList<double> reachRadii() const;  // l1 + l2, then |l1 − l2| when that is > 0 [m]
  // World ↔ pixels of the widget's plot area, one scale for both axes.
  ViewTransform transform() const { return viewFor(plotArea(QRectF(rect()))); }
  double spacing() const { return spacing_; }
  // The legend's entries, each at its place: in rows above the plot area, wrapped where the next
  // one would pass the target's right edge (a narrow pane gets two rows, not a cut-off label).
  struct LegendEntry {
    QString name;
    QPen pen;
    QPointF at;  // the left end of its line sample, relative to the target's top left
  };
  std::vector<LegendEntry> legend(const QRectF& target) const;
  QFont labelFont() const;  // the tick labels' and the legend's

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  struct Sample {
    double t;
    QPointF x, pd, pr;
  };
  QRectF plotArea(const QRectF& target) const;  // inside the axes' labels and the legend
  ViewTransform viewFor(const QRectF& area) const;
  QRectF worldBounds() const;  // what the view must show [m]
  QLineF faceWithin(const QRectF& world) const;
  void paint(QPainter& p, const QRectF& target, bool layer) const;
  static QPointF at(const Sample& s, Track which);
  // Strokes the kept samples after last[track] (the index of the last point drawn, updated);
  // then the tail from there to the latest sample, with the markers.
  void strokeKept(QPainter& p, QPointF origin, const ViewTransform& v,
                  std::array<size_t, 3>& last) const;
  void strokeTail(QPainter& p, QPointF origin, const ViewTransform& v,
                  const std::array<size_t, 3>& last) const;
  void updateLayer(const QRectF& area, const ViewTransform& v, qreal dpr) const;

  // What the widget has stroked: valid for one view, theme and generation of kept_.
  struct Layer {
    QImage image;
    double scale = 0;
    QPointF center;
    bool dark = false;
    long generation = -1;
    size_t drawn = 0;  // kept samples stroked
    std::array<size_t, 3> last{0, 0, 0};
  };

  struct KeptRun {
    int id;
    QString name;
    QColor colour;
    bool visible;
    QList<QPointF> path;  // [m], a point each kInitialSpacing moved, and the last
  };
  std::vector<KeptRun> runs_;

  Scenario sc_;
  std::vector<Sample> kept_;
  Sample latest_{};
  bool have_latest_ = false;
  double spacing_ = kInitialSpacing;
  long generation_ = 0;  // bumped whenever kept_ changes other than by appending
  mutable Layer layer_;
  bool dirty_ = true, dark_ = false, whole_ = false;
  QCheckBox* whole_box_ = nullptr;
};

}  // namespace implab::ui
