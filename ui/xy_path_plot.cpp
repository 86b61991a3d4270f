#include "xy_path_plot.h"

#include <QCheckBox>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>
#include <algorithm>
#include <cmath>

#include "chart_style.h"

namespace implab::ui {

namespace {
// Margins of the plot area inside the widget [px]: tick labels left and below, the legend above.
constexpr double kLeft = 62, kRight = 14, kTop = 34, kBottom = 44;
constexpr double kMinSpan = 0.02;   // the view never shows less than 2 cm across [m]
constexpr double kTickPixels = 70;  // about one tick per this many pixels

QColor kReach() { return QColor("#7f8c8d"); }
QColor kWall() { return QColor("#6e2c00"); }

double distance(QPointF a, QPointF b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

// A round step (1, 2, 5 × 10^k) of at least `raw`.
double niceStep(double raw) {
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

// The part of a convex polygon where n·(p − p0) <= 0 (Sutherland–Hodgman, one edge).
QPolygonF clipBehind(const QPolygonF& poly, QPointF p0, QPointF n) {
  auto side = [&](QPointF p) { return n.x() * (p.x() - p0.x()) + n.y() * (p.y() - p0.y()); };
  QPolygonF out;
  for (int i = 0; i < poly.size(); ++i) {
    const QPointF a = poly[i], b = poly[(i + 1) % poly.size()];
    const double sa = side(a), sb = side(b);
    if (sa <= 0) out << a;
    if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) out << a + (b - a) * (sa / (sa - sb));
  }
  return out;
}
}  // namespace

XyPathPlot::XyPathPlot(QWidget* parent) : QWidget(parent) {
  setMinimumSize(300, 300);
  whole_box_ = new QCheckBox(tr("whole workspace"), this);
  whole_box_->setToolTip(tr("Fit the outer reach circle as well as the paths"));
  connect(whole_box_, &QCheckBox::toggled, this, &XyPathPlot::setWholeWorkspace);
}

void XyPathPlot::setScenario(const Scenario& sc) {
  sc_ = sc;
  dirty_ = true;
}

void XyPathPlot::append(const std::vector<RunnerSample>& samples) {
  for (const RunnerSample& r : samples) {
    const Snapshot& s = r.main;
    if (have_latest_ && s.t < latest_.t) clear();  // a reset: start over
    const Sample p{s.t, {s.x(0), s.x(1)}, {s.pd(0), s.pd(1)}, {s.pr(0), s.pr(1)}};
    latest_ = p;
    have_latest_ = true;
    dirty_ = true;
    if (!kept_.empty()) {
      const Sample& last = kept_.back();
      if (distance(p.x, last.x) < spacing_ && distance(p.pd, last.pd) < spacing_ &&
          distance(p.pr, last.pr) < spacing_)
        continue;
    }
    kept_.push_back(p);
  }
  if (kept_.size() > kMaxPoints) {  // every other sample, and twice the spacing from now on
    std::vector<Sample> thin;
    thin.reserve(kept_.size() / 2 + 1);
    for (size_t i = 0; i < kept_.size(); i += 2) thin.push_back(kept_[i]);
    kept_.swap(thin);
    spacing_ *= 2;
  }
}

void XyPathPlot::truncateAfter(double t) {
  while (!kept_.empty() && kept_.back().t > t) kept_.pop_back();
  have_latest_ = !kept_.empty();
  if (have_latest_) latest_ = kept_.back();
  dirty_ = true;
}

void XyPathPlot::clear() {
  kept_.clear();
  have_latest_ = false;
  spacing_ = kInitialSpacing;
  dirty_ = true;
}

void XyPathPlot::refresh() {
  if (!dirty_ || !isVisible()) return;
  dirty_ = false;
  update();
}

void XyPathPlot::setDark(bool dark) {
  dark_ = dark;
  update();
}

void XyPathPlot::setWholeWorkspace(bool on) {
  whole_ = on;
  if (whole_box_->isChecked() != on) whole_box_->setChecked(on);
  update();
}

QList<QPointF> XyPathPlot::path(Track which) const {
  QList<QPointF> out;
  auto pick = [which](const Sample& s) {
    return which == Track::kX ? s.x : which == Track::kPd ? s.pd : s.pr;
  };
  for (const Sample& s : kept_) out.append(pick(s));
  if (have_latest_ && (kept_.empty() || kept_.back().t != latest_.t)) out.append(pick(latest_));
  return out;
}

QList<double> XyPathPlot::pathTimes() const {
  QList<double> out;
  for (const Sample& s : kept_) out.append(s.t);
  if (have_latest_ && (kept_.empty() || kept_.back().t != latest_.t)) out.append(latest_.t);
  return out;
}

QList<double> XyPathPlot::reachRadii() const {
  QList<double> r{sc_.arm.l1 + sc_.arm.l2};
  const double inner = std::abs(sc_.arm.l1 - sc_.arm.l2);
  if (inner > 0) r.append(inner);
  return r;
}

QRectF XyPathPlot::plotArea(const QRectF& target) const {
  return target.adjusted(kLeft, kTop, -kRight, -kBottom);
}

QRectF XyPathPlot::worldBounds() const {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto grow = [&](QPointF p) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  };
  for (Track k : {Track::kX, Track::kPd, Track::kPr})
    for (QPointF p : path(k)) grow(p);
  const double r = sc_.arm.l1 + sc_.arm.l2;
  if (whole_ || x0 > x1) {
    grow({-r, -r});
    grow({r, r});
  }
  const double margin = 0.06 * std::max(x1 - x0, y1 - y0);
  QRectF b(QPointF(x0 - margin, y0 - margin), QPointF(x1 + margin, y1 + margin));
  const QPointF c = b.center();
  if (b.width() < kMinSpan) b.setWidth(kMinSpan);
  if (b.height() < kMinSpan) b.setHeight(kMinSpan);
  b.moveCenter(c);
  return b;
}

ViewTransform XyPathPlot::viewFor(const QRectF& area) const {
  ViewTransform v;
  v.size = area.size();
  const QRectF b = worldBounds();
  v.fit(b.left(), b.right(), b.top(), b.bottom());  // QRectF in world units: top is the min Y
  return v;
}

QLineF XyPathPlot::faceWithin(const QRectF& world) const {
  if (!sc_.wall.enabled) return {};
  const Eigen::Vector2d n = wallNormal(sc_.wall.normal_deg);
  const QPointF p0(sc_.wall.x, sc_.wall.y), dir(-n(1), n(0));
  // Liang–Barsky: the parameter range of p0 + s·dir inside the rectangle.
  double lo = -1e300, hi = 1e300;
  const double p[2] = {p0.x(), p0.y()}, d[2] = {dir.x(), dir.y()};
  const double mins[2] = {world.left(), world.top()}, maxs[2] = {world.right(), world.bottom()};
  for (int i = 0; i < 2; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (p[i] < mins[i] || p[i] > maxs[i]) return {};
      continue;
    }
    double a = (mins[i] - p[i]) / d[i], b = (maxs[i] - p[i]) / d[i];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  if (!(hi > lo)) return {};
  return QLineF(p0 + lo * dir, p0 + hi * dir);
}

QLineF XyPathPlot::wallFace() const {
  const QRectF area = plotArea(QRectF(rect()));
  const ViewTransform v = viewFor(area);
  const QPointF a = v.toWorld({0, area.height()}), b = v.toWorld({area.width(), 0});
  return faceWithin(QRectF(a, b).normalized());
}

void XyPathPlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  whole_box_->move(int(width() - whole_box_->sizeHint().width() - kRight), 6);
  renderTo(&p, QRectF(rect()));
}

void XyPathPlot::renderTo(QPainter* painter, const QRectF& target) const {
  QPainter& p = *painter;
  p.save();
  p.setRenderHint(QPainter::Antialiasing, qEnvironmentVariableIsEmpty("IMPLAB_NO_AA"));
  const QColor bg = dark_ ? QColor("#1e2227") : QColor("#ffffff");
  const QColor fg = dark_ ? QColor("#d5d8dc") : QColor("#2d3436");
  const QColor grid = dark_ ? QColor("#353b43") : QColor("#e4e4e0");
  p.fillRect(target, bg);
  const QRectF area = plotArea(target);
  const ViewTransform v = viewFor(area);
  auto screen = [&](QPointF w) { return area.topLeft() + v.toScreen(w); };
  const QPointF w_lo = v.toWorld({0, area.height()}), w_hi = v.toWorld({area.width(), 0});
  const QRectF world = QRectF(w_lo, w_hi).normalized();

  // Grid and tick labels: one round step for both axes, as the scales are equal.
  const double step = niceStep(kTickPixels / v.scale);
  const int decimals = std::max(0, int(-std::floor(std::log10(step) + 1e-9)));
  QFont small = p.font();
  small.setPointSizeF(std::max(7.0, small.pointSizeF() * 0.9));
  p.setFont(small);
  const QFontMetricsF fm(small);
  for (double x = std::ceil(world.left() / step) * step; x <= world.right(); x += step) {
    const double sx = screen({x, 0}).x();
    p.setPen(QPen(grid, 1));
    p.drawLine(QPointF(sx, area.top()), QPointF(sx, area.bottom()));
    p.setPen(fg);
    const QString s = QString::number(std::abs(x) < step * 1e-6 ? 0.0 : x, 'f', decimals);
    p.drawText(QPointF(sx - fm.horizontalAdvance(s) / 2, area.bottom() + fm.ascent() + 4), s);
  }
  for (double y = std::ceil(world.top() / step) * step; y <= world.bottom(); y += step) {
    const double sy = screen({0, y}).y();
    p.setPen(QPen(grid, 1));
    p.drawLine(QPointF(area.left(), sy), QPointF(area.right(), sy));
    p.setPen(fg);
    const QString s = QString::number(std::abs(y) < step * 1e-6 ? 0.0 : y, 'f', decimals);
    p.drawText(QPointF(area.left() - fm.horizontalAdvance(s) - 5, sy + fm.ascent() / 2 - 1), s);
  }
  p.setPen(fg);
  p.drawText(QPointF(area.center().x() - fm.horizontalAdvance("X [m]") / 2, target.bottom() - 6),
             "X [m]");
  p.save();
  p.translate(target.left() + fm.ascent() + 2,
              area.center().y() + fm.horizontalAdvance("Y [m]") / 2);
  p.rotate(-90);
  p.drawText(QPointF(0, 0), "Y [m]");
  p.restore();

  p.setClipRect(area);
  // The wall: its side shaded, its face a solid line.
  const QLineF face = faceWithin(world);
  if (!face.isNull()) {
    const Eigen::Vector2d n = wallNormal(sc_.wall.normal_deg);
    QPolygonF box;
    box << world.topLeft() << world.topRight() << world.bottomRight() << world.bottomLeft();
    QPolygonF inside = clipBehind(box, QPointF(sc_.wall.x, sc_.wall.y), QPointF(n(0), n(1)));
    for (QPointF& q : inside) q = screen(q);
    QColor shade = kWall();
    shade.setAlpha(dark_ ? 60 : 35);
    p.setPen(Qt::NoPen);
    p.setBrush(shade);
    p.drawPolygon(inside);
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(dark_ ? kWall().lighter(180) : kWall(), 2.5));
    p.drawLine(screen(face.p1()), screen(face.p2()));
  }
  // Reach circles around the base.
  p.setPen(QPen(kReach(), 1.4, Qt::DashLine));
  const QPointF base = screen({0, 0});
  for (double r : reachRadii()) p.drawEllipse(base, r * v.scale, r * v.scale);
  p.setPen(QPen(kReach(), 1.4));
  p.drawLine(base - QPointF(5, 0), base + QPointF(5, 0));
  p.drawLine(base - QPointF(0, 5), base + QPointF(0, 5));

  // The paths, Pd under Pr under X.
  using namespace colours;
  struct Style {
    Track track;
    QColor colour;
    double width;
  };
  const Style styles[] = {
      {Track::kPd, kDesired, 1.4}, {Track::kPr, kModified, 1.6}, {Track::kX, kActual, 2.2}};
  for (const Style& s : styles) {
    const QList<QPointF> pts = path(s.track);
    if (pts.isEmpty()) continue;
    QPolygonF poly;
    poly.reserve(pts.size());
    for (QPointF q : pts) poly << screen(q);
    const QColor c = dark_ && s.track == Track::kX ? QColor("#d5d8dc") : s.colour;
    p.setPen(QPen(c, s.width));
    p.drawPolyline(poly);
    p.setBrush(c);
    p.drawEllipse(poly.back(), 3.5, 3.5);
    p.setBrush(Qt::NoBrush);
  }
  p.setClipping(false);
  p.setPen(QPen(fg, 1));
  p.drawRect(area);

  // Legend, above the plot area.
  struct Entry {
    QString name;
    QPen pen;
  };
  const Entry entries[] = {{tr("X (end effector)"), QPen(dark_ ? QColor("#d5d8dc") : kActual, 2.2)},
                           {tr("Pd"), QPen(kDesired, 1.4)},
                           {tr("Pr"), QPen(kModified, 1.6)},
                           {tr("wall face"), QPen(dark_ ? kWall().lighter(180) : kWall(), 2.5)},
                           {tr("reach |l1−l2|, l1+l2"), QPen(kReach(), 1.4, Qt::DashLine)}};
  double lx = area.left();
  const double ly = target.top() + kTop / 2;
  for (const Entry& e : entries) {
    p.setPen(e.pen);
    p.drawLine(QPointF(lx, ly), QPointF(lx + 22, ly));
    p.setPen(fg);
    p.drawText(QPointF(lx + 27, ly + fm.ascent() / 2 - 1), e.name);
    lx += 27 + fm.horizontalAdvance(e.name) + 16;
  }
  p.restore();
}

}  // namespace implab::ui
