#include "arm_view.h"

#include <QFontMetricsF>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "chart_style.h"

namespace implab::ui {

namespace {
constexpr size_t kTrailPoints = 400;    // about 2 s of trail at the frame rate
constexpr double kHandleOffset = 0.06;  // rotate handle: this far along the face [m]
constexpr double kHandleClear = 0.035;  // the end effector nearer than this moves it [m]
constexpr double kWallExtent = 3.0;     // the drawn half-plane reaches this far [m]
constexpr double kPickPixels = 8.0;

QPointF qp(const Eigen::Vector2d& v) { return {v(0), v(1)}; }

}  // namespace

ViewPalette ViewPalette::light() {
  return {QColor("#fbfbf8"), QColor("#e6e6e0"),         QColor("#cfcfc6"), QColor("#3a3a3a"),
          QColor("#34495e"), QColor("#f4f4f0"),         QColor("#2c3e50"), QColor("#2471a3"),
          QColor("#d35400"), QColor("#7f8c8d"),         QColor("#2d3436"), QColor("#95a5a6"),
          QColor("#c0392b"), QColor(96, 125, 139, 130), QColor("#8e44ad")};
}

ViewPalette ViewPalette::dark() {
  return {QColor("#1e2227"), QColor("#2a2f36"),          QColor("#3a414a"), QColor("#d5d8dc"),
          QColor("#aeb6bf"), QColor("#1e2227"),          QColor("#ecf0f1"), QColor("#5dade2"),
          QColor("#f0b27a"), QColor("#7f8c8d"),          QColor("#d5d8dc"), QColor("#5d6d7e"),
          QColor("#ec7063"), QColor(176, 190, 197, 110), QColor("#bb8fce")};
}

ArmView::ArmView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(320, 260);
  setFocusPolicy(Qt::ClickFocus);
  setScenario(sc_);
}

void ArmView::setScenario(const Scenario& sc) {
  sc_ = sc;
  invalidateBackground();
  update();
}

void ArmView::setFrame(const Snapshot& s, const std::optional<Snapshot>& ghost) {
  snap_ = s;
  ghost_ = ghost;
  if (drag_ != Drag::kRotate) {  // the handle under the mouse stays where it is
    const Eigen::Vector2d n = wallNormal(sc_.wall.normal_deg);
    const Eigen::Vector2d face(sc_.wall.x, sc_.wall.y), along(n(1), -n(0));
    const Eigen::Vector2d here = face + kHandleOffset * handle_side_ * along;
    const Eigen::Vector2d there = face - kHandleOffset * handle_side_ * along;
    if ((s.x - here).norm() < kHandleClear && (s.x - there).norm() > (s.x - here).norm()) {
      handle_side_ = -handle_side_;
      invalidateBackground();
    }
  }
  update();
}

void ArmView::addTrail(const Eigen::Vector2d& pd, const Eigen::Vector2d& pr) {
  trail_pd_.push_back(qp(pd));
  trail_pr_.push_back(qp(pr));
  while (trail_pd_.size() > kTrailPoints) trail_pd_.pop_front();
  while (trail_pr_.size() > kTrailPoints) trail_pr_.pop_front();
}

void ArmView::clearTrails() {
  trail_pd_.clear();
  trail_pr_.clear();
}

void ArmView::setDark(bool dark) {
  pal_ = dark ? ViewPalette::dark() : ViewPalette::light();
  invalidateBackground();
  update();
}

void ArmView::fitWorkspace() {
  const double r = sc_.arm.l1 + sc_.arm.l2;
  view_.size = size();
  view_.fit(-1.05 * r, 1.4 * r, -1.12 * r, 1.12 * r);
  invalidateBackground();
  update();
}

void ArmView::resizeEvent(QResizeEvent*) {
  view_.size = size();
  invalidateBackground();
  if (!fitted_) {
    fitWorkspace();
    fitted_ = true;
  }
}

QPointF ArmView::wallFaceOnScreen() const { return view_.toScreen({sc_.wall.x, sc_.wall.y}); }

QPointF ArmView::rotateHandleOnScreen() const {
  const Eigen::Vector2d n = wallNormal(sc_.wall.normal_deg);
  const Eigen::Vector2d handle_dir = handle_side_ * Eigen::Vector2d(n(1), -n(0));  // normal ∓ 90°
  return view_.toScreen(qp(Eigen::Vector2d(sc_.wall.x, sc_.wall.y) + kHandleOffset * handle_dir));
}

bool ArmView::onWall(QPointF screen) const {
  const Eigen::Vector2d n = wallNormal(sc_.wall.normal_deg);
  const QPointF w = view_.toWorld(screen);
  const double depth = -n.dot(Eigen::Vector2d(w.x() - sc_.wall.x, w.y() - sc_.wall.y));
  return depth > -kPickPixels / view_.scale;  // inside, or within a few pixels of the face
}

// ---------------------------------------------------------------------------------------------
// Painting

// The static layer changes only with the view, the scenario, the size or the palette; drawing it
// (the hatched half-plane above all) is most of a frame's cost, so it is kept in a pixmap.
void ArmView::paintBackground(QPainter& p) {
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), pal_.background);
  drawGrid(p);
  // Reach boundary: where the arm can reach (dashed), and the inner hole for unequal links.
  p.setPen(QPen(pal_.reach, 1.2, Qt::DashLine));
  p.setBrush(Qt::NoBrush);
  const QPointF o = view_.toScreen({0, 0});
  const double r_out = (sc_.arm.l1 + sc_.arm.l2) * view_.scale;
  p.drawEllipse(o, r_out, r_out);
  const double r_in = std::abs(sc_.arm.l1 - sc_.arm.l2) * view_.scale;
  if (r_in > 1) p.drawEllipse(o, r_in, r_in);
  drawWall(p);
}

void ArmView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  paintScene(p, devicePixelRatioF());
}

void ArmView::paintScene(QPainter& p, qreal dpr) {
  // Never fewer background pixels than widget pixels: a small frame's painter scales it down.
  dpr = std::max<qreal>(dpr, 1.0);
  if (!background_valid_ || background_.size() != size() * dpr ||
      background_.devicePixelRatio() != dpr) {
    background_ = QPixmap(size() * dpr);
    background_.setDevicePixelRatio(dpr);
    QPainter bp(&background_);
    paintBackground(bp);
    background_valid_ = true;
  }
  p.drawPixmap(0, 0, background_);
  p.setRenderHint(QPainter::Antialiasing);
  // Trails of Pd and Pr.
  auto trail = [&](const std::deque<QPointF>& pts, QColor c) {
    if (pts.size() < 2) return;
    QPainterPath path(view_.toScreen(pts.front()));
    for (const QPointF& q : pts) path.lineTo(view_.toScreen(q));
    c.setAlpha(150);
    p.setPen(QPen(c, 1.6));
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
  };
  trail(trail_pd_, pal_.desired);
  trail(trail_pr_, pal_.modified);
  if (ghost_) drawArm(p, *ghost_, 0.35, true);
  drawArm(p, snap_, 1.0, false);
  drawMarkers(p);
  drawForce(p);
  drawWallLabel(p);
  if (ghost_) drawGhostLabel(p);
  if (perturbation_.active) {
    const QPointF ee = view_.toScreen(qp(snap_.x)), a = view_.toScreen(qp(perturbation_.anchor));
    p.setPen(QPen(pal_.perturbation, 2, Qt::DashLine));
    p.drawLine(ee, a);
    p.setBrush(pal_.perturbation);
    p.drawEllipse(a, 4, 4);
  }
  drawLegend(p);
}

void ArmView::drawGrid(QPainter& p) {
  const QPointF tl = view_.toWorld({0, 0}), br = view_.toWorld({double(width()), double(height())});
  const double minor = niceStep(28.0 / view_.scale);  // at least 28 px apart
  const double major = niceStep(minor * 1.9);         // 0.05 → 0.1, 0.1 → 0.2, 0.02 → 0.05
  QFont f = font();
  f.setPointSizeF(f.pointSizeF() * 0.85);
  p.setFont(f);
  for (int pass = 0; pass < 2; ++pass) {
    const double step = pass == 0 ? minor : major;
    p.setPen(QPen(pass == 0 ? pal_.grid : pal_.grid_major, pass == 0 ? 0.8 : 1.0));
    for (double x = std::ceil(tl.x() / step) * step; x <= br.x(); x += step) {
      const double sx = view_.toScreen({x, 0}).x();
      p.drawLine(QPointF(sx, 0), QPointF(sx, height()));
    }
    for (double y = std::ceil(br.y() / step) * step; y <= tl.y(); y += step) {
      const double sy = view_.toScreen({0, y}).y();
      p.drawLine(QPointF(0, sy), QPointF(width(), sy));
    }
  }
  // Axis labels on the major lines, in metres.
  p.setPen(pal_.text);
  for (double x = std::ceil(tl.x() / major) * major; x <= br.x(); x += major) {
    const double sx = view_.toScreen({x, 0}).x();
    p.drawText(QPointF(sx + 3, height() - 6), QString::number(std::abs(x) < 1e-12 ? 0 : x, 'g', 3));
  }
  // Y's labels stop above the bottom-left corner, which holds the force arrow's scale and the
  // scale bar (drawn from height − 74 px down): a label there ran into them.
  const double corner_top = height() - 78.0;
  for (double y = std::ceil(br.y() / major) * major; y <= tl.y(); y += major) {
    const double sy = view_.toScreen({0, y}).y();
    if (sy - 3 > corner_top) continue;
    p.drawText(QPointF(4, sy - 3), QString::number(std::abs(y) < 1e-12 ? 0 : y, 'g', 3));
  }
  // Scale bar, bottom left.
  const double bar = niceStep(90.0 / view_.scale);
  const QPointF a(16, height() - 34), b(16 + bar * view_.scale, height() - 34);
  p.setPen(QPen(pal_.text, 2));
  p.drawLine(a, b);
  p.drawLine(a + QPointF(0, -4), a + QPointF(0, 4));
  p.drawLine(b + QPointF(0, -4), b + QPointF(0, 4));
  const QString label = bar >= 0.01 ? QStringLiteral("%1 cm").arg(bar * 100, 0, 'g', 3)
                                    : QStringLiteral("%1 mm").arg(bar * 1000, 0, 'g', 3);
  p.drawText(QPointF(a.x(), a.y() - 8), label + QStringLiteral("   (X, Y in m)"));
}

void ArmView::drawWall(QPainter& p) {
  const Eigen::Vector2d n = wallNormal(sc_.wall.normal_deg);
  const Eigen::Vector2d t(-n(1), n(0));
  const Eigen::Vector2d pw(sc_.wall.x, sc_.wall.y);
  const QPointF a = view_.toScreen(qp(pw - kWallExtent * t)),
                b = view_.toScreen(qp(pw + kWallExtent * t));
  const QPointF c = view_.toScreen(qp(pw + kWallExtent * t - kWallExtent * n));
  const QPointF d = view_.toScreen(qp(pw - kWallExtent * t - kWallExtent * n));
  QPolygonF region({a, b, c, d});
  if (sc_.wall.enabled) {
    QColor fill = pal_.wall;
    fill.setAlpha(40);
    p.setPen(Qt::NoPen);
    p.setBrush(fill);
    p.drawPolygon(region);
    QBrush hatch(pal_.wall, Qt::BDiagPattern);
    QTransform tr;
    tr.scale(1.6, 1.6);
    hatch.setTransform(tr);
    p.setBrush(hatch);
    p.drawPolygon(region);
    p.setPen(QPen(pal_.wall_face, 3));
  } else {
    p.setPen(QPen(pal_.wall, 1.2, Qt::DotLine));  // removed: only its outline, to restore it
  }
  p.drawLine(a, b);
  // Face point and rotate handle.
  const QPointF face = wallFaceOnScreen(), handle = rotateHandleOnScreen();
  p.setPen(QPen(pal_.wall_face, 1.2));
  p.setBrush(pal_.background);
  p.drawRect(QRectF(face - QPointF(4, 4), QSizeF(8, 8)));
  p.drawEllipse(handle, 6, 6);
  p.drawLine(face, handle);
}

// The wall's label beside its rotate handle, on the first side the arm, the force's label and
// the ghost's arm leave free (above right, below right, above left, below left): drawn with the
// static wall, the arm passed over it when the end effector worked near the handle.
void ArmView::drawWallLabel(QPainter& p) {
  wall_label_ = {};
  const QString label = sc_.wall.enabled
                            ? QStringLiteral("wall  Ke = %1 N/m").arg(sc_.wall.ke, 0, 'g', 4)
                            : QStringLiteral("wall removed (double-click to restore)");
  p.save();
  QFont small = font();  // the grid labels' size, as when the label was drawn with the grid
  small.setPointSizeF(small.pointSizeF() * 0.85);
  p.setFont(small);
  const QFontMetricsF fm(small);
  const QSizeF size(fm.horizontalAdvance(label), fm.height());
  const QPointF h = rotateHandleOnScreen();
  const double r = std::max(6.0, 0.012 * view_.scale);  // the links' drawn width
  // The links as points every few pixels, each with the links' half width around it.
  QList<QPointF> arm;
  auto sample = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const QPointF sa = view_.toScreen(qp(a)), sb = view_.toScreen(qp(b));
    const int n = std::max(1, int(std::hypot(sb.x() - sa.x(), sb.y() - sa.y()) / 3.0));
    for (int i = 0; i <= n; ++i) arm.append(sa + (sb - sa) * (double(i) / n));
  };
  sample(Eigen::Vector2d::Zero(), snap_.elbow);
  sample(snap_.elbow, snap_.x);
  if (ghost_) {
    sample(Eigen::Vector2d::Zero(), ghost_->elbow);
    sample(ghost_->elbow, ghost_->x);
  }
  auto clear = [&](const QRectF& box) {
    if (!force_label_.isEmpty() && force_label_.intersects(box)) return false;
    const QRectF near = box.adjusted(-r, -r, r, r);
    return std::none_of(arm.begin(), arm.end(), [&](const QPointF& q) { return near.contains(q); });
  };
  const double up = -8 - fm.ascent(), down = 8;
  const QList<QPointF> corners = {h + QPointF(12, up), h + QPointF(12, down),
                                  h + QPointF(-12 - size.width(), up),
                                  h + QPointF(-12 - size.width(), down)};
  QRectF box(corners.front(), size);
  for (const QPointF& c : corners)
    if (clear(QRectF(c, size))) {
      box = QRectF(c, size);
      break;
    }
  p.setPen(pal_.text);
  p.drawText(QPointF(box.left(), box.top() + fm.ascent()), label);
  p.restore();
  wall_label_ = box;
}

void ArmView::drawArm(QPainter& p, const Snapshot& s, double alpha, bool ghost) {
  const QPointF base = view_.toScreen({0, 0}), elbow = view_.toScreen(qp(s.elbow)),
                ee = view_.toScreen(qp(s.x));
  if (!ghost) {  // the base mount: a hatched block under a triangle
    const double w = 14;
    QPolygonF tri({base, base + QPointF(-w, 2 * w), base + QPointF(w, 2 * w)});
    p.setPen(QPen(pal_.link, 1.5));
    p.setBrush(pal_.grid_major);
    p.drawPolygon(tri);
    p.setBrush(QBrush(pal_.link, Qt::BDiagPattern));
    p.drawRect(QRectF(base + QPointF(-1.6 * w, 2 * w), QSizeF(3.2 * w, 7)));
  }
  QColor link = ghost ? pal_.ghost : pal_.link;
  if (!ghost) link.setAlphaF(alpha);
  const double width = std::max(6.0, 0.012 * view_.scale);
  p.setPen(QPen(link, width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.drawPolyline(QPolygonF({base, elbow, ee}));
  const double jr = width * 0.55;
  p.setPen(QPen(link, 2));
  p.setBrush(ghost ? QBrush(Qt::NoBrush) : QBrush(pal_.joint));
  p.drawEllipse(base, jr, jr);
  p.drawEllipse(elbow, jr, jr);
  p.setBrush(ghost ? pal_.ghost : pal_.effector);
  p.drawEllipse(ee, jr * 0.9, jr * 0.9);
}

// The ghost's label, below right of its end effector (left where it would pass the scene's edge),
// moved down a line at a time off the live force's label and the live arm's joints: in contact
// the two end effectors are a few centimetres apart, and the labels were drawn over each other.
void ArmView::drawGhostLabel(QPainter& p) {
  const QString label =
      QStringLiteral("ghost: no filter, |f| = %1 N").arg(ghost_->f.norm(), 0, 'f', 1);
  const QFontMetricsF fm(p.font());
  const double w = fm.horizontalAdvance(label), line = fm.height();
  const QPointF ee = view_.toScreen(qp(ghost_->x));
  QPointF at = ee + QPointF(12, 52);
  if (at.x() + w > p.window().right() - 4) at.setX(std::max(4.0, ee.x() - 12 - w));
  const double r = std::max(6.0, 0.012 * view_.scale);  // the joints' drawn size, and a margin
  auto around = [&](const Eigen::Vector2d& x) {
    const QPointF c = view_.toScreen(qp(x));
    return QRectF(c - QPointF(2 * r, 2 * r), QSizeF(4 * r, 4 * r));
  };
  const QList<QRectF> taken = {force_label_, wall_label_, around(snap_.x), around(snap_.elbow)};
  auto clear = [&](const QRectF& box) {
    for (const QRectF& t : taken)
      if (!t.isEmpty() && t.intersects(box)) return false;
    return true;
  };
  for (int i = 0; i < 8; ++i) {
    if (clear(QRectF(at.x(), at.y() - fm.ascent(), w, line))) break;
    at.ry() += line;
  }
  p.setPen(pal_.text);
  p.drawText(at, label);
}

void ArmView::drawMarkers(QPainter& p) {
  const QPointF pd = view_.toScreen(qp(snap_.pd)), pr = view_.toScreen(qp(snap_.pr));
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(pal_.desired, 2));
  p.drawEllipse(pd, 7, 7);
  p.drawLine(pd + QPointF(-10, 0), pd + QPointF(10, 0));
  p.drawLine(pd + QPointF(0, -10), pd + QPointF(0, 10));
  p.setPen(QPen(pal_.modified, 2));
  p.drawPolygon(QPolygonF(
      {pr + QPointF(0, -7), pr + QPointF(7, 0), pr + QPointF(0, 7), pr + QPointF(-7, 0)}));
}

double ArmView::forceScale() {
  // Newtons per centimetre of arrow, from 1-2-5 steps, so that the arrow stays under ~8 cm;
  // it only grows quickly and shrinks slowly (hysteresis), so the scale does not flicker.
  const double f = snap_.f.norm();
  const double wanted = niceStep(std::max(f / 8.0, 0.1));
  if (wanted > force_scale_ || wanted < force_scale_ / 10) force_scale_ = wanted;
  return force_scale_;
}

void ArmView::drawForce(QPainter& p) {
  force_label_ = {};
  const double scale = forceScale();  // [N/cm]
  const Eigen::Vector2d f = snap_.f;
  const double len_m = f.norm() / scale * 0.01;
  if (len_m * view_.scale > 2) {
    const QPointF ee = view_.toScreen(qp(snap_.x));
    const QPointF tip = view_.toScreen(qp(snap_.x + f.normalized() * len_m));
    p.setPen(QPen(pal_.force, 3, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(ee, tip);
    const QPointF dir = (tip - ee) / std::hypot((tip - ee).x(), (tip - ee).y());
    const QPointF nrm(-dir.y(), dir.x());
    p.setBrush(pal_.force);
    p.drawPolygon(QPolygonF({tip + dir * 4, tip - dir * 10 + nrm * 5, tip - dir * 10 - nrm * 5}));
    p.setPen(pal_.force);
    const QString label = QStringLiteral("|f| = %1 N").arg(f.norm(), 0, 'f', 2);
    const QFontMetricsF fm(p.font());
    const QPointF at = tip + QPointF(10, 22);
    force_label_ = QRectF(at.x(), at.y() - fm.ascent(), fm.horizontalAdvance(label), fm.height());
    p.drawText(at, label);
  }
  p.setPen(pal_.text);
  p.drawText(QPointF(16, height() - 62),
             QStringLiteral("force arrow: 1 cm = %1 N").arg(scale, 0, 'g', 3));
}

void ArmView::drawLegend(QPainter& p) {
  const double x = width() - 226, y = 14;
  QRectF box(x - 8, y - 6, 220, 92);
  QColor bg = pal_.background;
  bg.setAlpha(220);
  p.setPen(QPen(pal_.grid_major, 1));
  p.setBrush(bg);
  p.drawRoundedRect(box, 4, 4);
  auto row = [&](int i, QColor c, const QString& text, int kind) {
    const QPointF m(x + 8, y + 10 + i * 19);
    p.setPen(QPen(c, 2));
    p.setBrush(kind == 2 ? QBrush(c) : QBrush(Qt::NoBrush));
    if (kind == 0) p.drawEllipse(m, 5, 5);
    if (kind == 1)
      p.drawPolygon(QPolygonF(
          {m + QPointF(0, -5), m + QPointF(5, 0), m + QPointF(0, 5), m + QPointF(-5, 0)}));
    if (kind == 2) p.drawEllipse(m, 4, 4);
    if (kind == 3) p.drawLine(m - QPointF(7, 0), m + QPointF(7, 0));
    p.setPen(pal_.text);
    p.drawText(m + QPointF(16, 5), text);
  };
  row(0, pal_.desired, tr("desired Pd"), 0);
  row(1, pal_.modified, tr("modified Pr = Pd − e"), 1);
  row(2, pal_.effector, tr("end effector X"), 2);
  row(3, pal_.force, tr("force of the end effector"), 3);
}

// ---------------------------------------------------------------------------------------------
// Mouse

void ArmView::mousePressEvent(QMouseEvent* e) {
  press_screen_ = e->position();
  press_center_ = view_.center;
  press_wall_ = {sc_.wall.x, sc_.wall.y};
  const QPointF handle = rotateHandleOnScreen();
  if (e->button() != Qt::LeftButton) return;
  if (e->modifiers() & Qt::ControlModifier) {
    drag_ = Drag::kPerturb;
    perturbation_.active = true;
    const QPointF w = view_.toWorld(e->position());
    perturbation_.anchor = Eigen::Vector2d(w.x(), w.y());
    emit perturbationChanged(perturbation_);
  } else if (std::hypot(e->position().x() - handle.x(), e->position().y() - handle.y()) <
             kPickPixels + 2) {
    drag_ = Drag::kRotate;
  } else if (sc_.wall.enabled && onWall(e->position())) {
    drag_ = Drag::kWall;
  } else {
    drag_ = Drag::kPan;
  }
}

void ArmView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF now = e->position();
  switch (drag_) {
    case Drag::kNone: {
      const QPointF h = rotateHandleOnScreen();
      if (std::hypot(now.x() - h.x(), now.y() - h.y()) < kPickPixels + 2)
        setCursor(Qt::CrossCursor);
      else if (sc_.wall.enabled && onWall(now))
        setCursor(Qt::SizeAllCursor);
      else
        unsetCursor();
      return;
    }
    case Drag::kPan:
      view_.center = press_center_ -
                     QPointF((now - press_screen_).x(), -(now - press_screen_).y()) / view_.scale;
      invalidateBackground();
      update();
      return;
    case Drag::kWall: {
      // A kinematic move along the normal only: the face slides, it does not tilt or shear.
      const Eigen::Vector2d n = wallNormal(sc_.wall.normal_deg);
      const QPointF dw = view_.toWorld(now) - view_.toWorld(press_screen_);
      const double along = n.dot(Eigen::Vector2d(dw.x(), dw.y()));
      emit wallMoved(press_wall_.x() + along * n(0), press_wall_.y() + along * n(1));
      return;
    }
    case Drag::kRotate: {
      // The handle lies along the face at the normal ∓ 90°: the normal is the mouse's angle ± 90°.
      const QPointF w = view_.toWorld(now);
      const double deg =
          std::atan2(w.y() - sc_.wall.y, w.x() - sc_.wall.x) * 180.0 / M_PI + 90.0 * handle_side_;
      emit wallRotated(std::remainder(deg, 360.0));
      return;
    }
    case Drag::kPerturb: {
      const QPointF w = view_.toWorld(now);
      perturbation_.anchor = Eigen::Vector2d(w.x(), w.y());
      emit perturbationChanged(perturbation_);
      update();
      return;
    }
  }
}

void ArmView::mouseReleaseEvent(QMouseEvent*) {
  if (drag_ == Drag::kPerturb) {
    perturbation_.active = false;
    emit perturbationChanged(perturbation_);
  }
  drag_ = Drag::kNone;
  update();
}

void ArmView::mouseDoubleClickEvent(QMouseEvent* e) {
  if (onWall(e->position())) emit wallToggled();
}

void ArmView::wheelEvent(QWheelEvent* e) {
  view_.zoomAt(e->position(), std::pow(1.0015, e->angleDelta().y()));
  invalidateBackground();
  update();
}

}  // namespace implab::ui
