// The scene: the arm in metres, Y up, with a grid and a scale bar; base, links, joints and end
// effector; the desired point Pd and the modified point Pr with short trails; the reach boundary
// (dashed); the wall as a hatched half-plane with its face; the contact force as an arrow whose
// scale is stated; the ghost arm (filter off) translucent; the perturbation spring as a line.
//
// Mouse: drag the wall (or its face) to move it along its normal; drag the round handle on the
// face to turn it; double-click the wall to remove or restore it; Ctrl+drag anywhere to pull the
// end effector with a spring (MuJoCo's perturbation); wheel to zoom; drag the background to pan.
// The view only reports what the user did (signals); the main window changes the scenario.
#pragma once

#include <QPixmap>
#include <QWidget>
#include <deque>
#include <optional>

#include "implab/environment.h"
#include "implab/scenario.h"
#include "implab/simulator.h"
#include "view_transform.h"

namespace implab::ui {

struct ViewPalette {
  QColor background, grid, grid_major, text, link, joint, effector, desired, modified, wall,
      wall_face, reach, force, ghost, perturbation;
  static ViewPalette light();
  static ViewPalette dark();
};

class ArmView : public QWidget {
  Q_OBJECT
 public:
  explicit ArmView(QWidget* parent = nullptr);

  void setScenario(const Scenario& sc);
  void setFrame(const Snapshot& s, const std::optional<Snapshot>& ghost);
  void addTrail(const Eigen::Vector2d& pd, const Eigen::Vector2d& pr);
  void clearTrails();
  void setDark(bool dark);

  const ViewTransform& transform() const { return view_; }
  void fitWorkspace();
  // Screen position of the wall's face point (for tests and the help overlay).
  QPointF wallFaceOnScreen() const;
  QPointF rotateHandleOnScreen() const;
  QRectF wallLabelRect() const { return wall_label_; }  // where the last paint wrote the label

  QSize sizeHint() const override { return {760, 640}; }

  // The whole scene at the widget's size, into any painter: paintEvent uses it, and so do video
  // frames (offscreen, into a QImage; dpr is the pixels per widget pixel of that painter).
  void paintScene(QPainter& p, qreal dpr);

 signals:
  void wallMoved(double x, double y);   // new point on the face [m]
  void wallRotated(double normal_deg);  // new normal direction [deg]
  void wallToggled();
  void perturbationChanged(const implab::Perturbation& p);

 protected:
  void paintEvent(QPaintEvent*) override;
  void resizeEvent(QResizeEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent*) override;

 private:
  enum class Drag { kNone, kPan, kWall, kRotate, kPerturb };
  void invalidateBackground() { background_valid_ = false; }
  void paintBackground(QPainter& p);  // grid, reach, wall: cached in background_
  bool onWall(QPointF screen) const;  // on the face line or inside the hatched region
  void drawGrid(QPainter& p);
  void drawWall(QPainter& p);
  void drawWallLabel(QPainter& p);  // per frame: it keeps clear of the arm
  void drawArm(QPainter& p, const Snapshot& s, double alpha, bool ghost);
  void drawMarkers(QPainter& p);
  void drawForce(QPainter& p);
  void drawGhostLabel(QPainter& p);
  QRectF force_label_;  // where drawForce wrote |f| in this paint (empty: no arrow)
  QRectF wall_label_;   // where drawWallLabel wrote the wall's label in this paint
  void drawLegend(QPainter& p);
  double forceScale();  // [N per cm of screen-world], a 1-2-5 value that keeps the arrow short

  ViewTransform view_;
  QPixmap background_;
  bool background_valid_ = false;
  bool fitted_ = false;
  ViewPalette pal_ = ViewPalette::light();
  Scenario sc_;
  Snapshot snap_;
  std::optional<Snapshot> ghost_;
  std::deque<QPointF> trail_pd_, trail_pr_;
  Perturbation perturbation_;
  double force_scale_ = 1.0;

  Drag drag_ = Drag::kNone;
  // Which way along the face the rotate handle lies from the face point: +1 at the normal − 90°,
  // −1 at + 90°. It changes sides when the end effector comes within kHandleClear of it (not
  // while it is dragged), so that the handle and its label never sit on the contact.
  double handle_side_ = 1.0;
  QPointF press_screen_;
  QPointF press_center_;
  QPointF press_wall_;  // world
};

}  // namespace implab::ui
