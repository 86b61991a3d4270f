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
constexpr double kMinPixels = 1.0;  // drawn points at least this far apart [px]

QColor kReach() { return QColor("#7f8c8d"); }
QColor kWall() { return QColor("#6e2c00"); }

// "reach l1 + l2 = 0.32 m", or both radii for unequal links.
QString reachLabel(const QList<double>& radii) {
  if (radii.size() == 1) return XyPathPlot::tr("reach l1 + l2 = %1 m").arg(radii[0], 0, 'g', 4);
  return XyPathPlot::tr("reach |l1 − l2| = %1, l1 + l2 = %2 m")
      .arg(radii[1], 0, 'g', 4)
      .arg(radii[0], 0, 'g', 4);
}

double distance(QPointF a, QPointF b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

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
// Every other element, from the first: how a path past kMaxPoints is thinned.
template <class C>
C everyOther(const C& v) {
  C thin;
  thin.reserve(v.size() / 2 + 1);
  for (decltype(v.size()) i = 0; i < v.size(); i += 2) thin.push_back(v[i]);
  return thin;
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

void XyPathPlot::setKeptRuns(const std::vector<OverlayTrace>& runs) {
  runs_.clear();
  for (const OverlayTrace& t : runs) {
    KeptRun k{t.id, t.name, t.colour, t.visible, {}};
    if (t.points) {
      // The path as the live one is kept: a point when X has moved kInitialSpacing, and the last.
      for (const OverlayPoint& o : *t.points) {
        const QPointF q(o.x, o.y);
        if (k.path.isEmpty() ||
            std::hypot(q.x() - k.path.back().x(), q.y() - k.path.back().y()) >= kInitialSpacing)
          k.path.append(q);
      }
      if (!t.points->empty()) {
        const QPointF end(t.points->back().x, t.points->back().y);
        if (k.path.back() != end) k.path.append(end);
      }
      // At most kMaxPoints, as the live path: every other point (the last kept), so that a
      // frame's cost stays bounded however long the run.
      while (k.path.size() > qsizetype(kMaxPoints)) {
        const QPointF last = k.path.back();
        k.path = everyOther(k.path);
        if (k.path.back() != last) k.path.append(last);
      }
    }
    runs_.push_back(std::move(k));
  }
  dirty_ = true;
  update();
}

void XyPathPlot::setKeptVisible(int id, bool visible) {
  for (KeptRun& k : runs_)
    if (k.id == id && k.visible != visible) {
      k.visible = visible;
      dirty_ = true;
      update();
    }
}

QList<QPointF> XyPathPlot::keptPath(int id) const {
  for (const KeptRun& k : runs_)
    if (k.id == id && k.visible) return k.path;
  return {};
}

void XyPathPlot::append(const std::vector<RunnerSample>& samples) {
  for (const RunnerSample& r : samples) {
    const Snapshot& s = r.main;
    if (have_latest_ && s.t < latest_.t) clear();  // a reset: start over
    const Sample p{s.t, {s.x(0), s.x(1)}, {s.pd(0), s.pd(1)}, {s.pr(0), s.pr(1)}};
    latest_ = p;
    have_latest_ = true;
    if (!kept_.empty()) {
      const Sample& last = kept_.back();
      // Not kept: within a spacing of the last kept sample (a fraction of a pixel), so the
      // picture does not change and no repaint is asked for; a resting arm costs nothing.
      if (distance(p.x, last.x) < spacing_ && distance(p.pd, last.pd) < spacing_ &&
          distance(p.pr, last.pr) < spacing_)
        continue;
    }
    kept_.push_back(p);
    dirty_ = true;
  }
  if (kept_.size() > kMaxPoints) {  // every other sample, and twice the spacing from now on
    kept_ = everyOther(kept_);
    spacing_ *= 2;
    ++generation_;
  }
}

void XyPathPlot::truncateAfter(double t) {
  while (!kept_.empty() && kept_.back().t > t) kept_.pop_back();
  ++generation_;
  have_latest_ = !kept_.empty();
  if (have_latest_) latest_ = kept_.back();
  dirty_ = true;
}

void XyPathPlot::clear() {
  kept_.clear();
  ++generation_;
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

QFont XyPathPlot::labelFont() const {
  QFont small = font();
  small.setPointSizeF(std::max(7.0, small.pointSizeF() * 0.9));
  return small;
}

std::vector<XyPathPlot::LegendEntry> XyPathPlot::legend(const QRectF& target) const {
  std::vector<LegendEntry> entries = {
      {tr("X (end effector)"), QPen(dark_ ? QColor("#d5d8dc") : colours::kActual, 2.0), {}},
      {tr("Pd"), QPen(colours::kDesired, 1.5), {}},
      {tr("Pr"), QPen(colours::kModified, 1.5), {}},
      {tr("wall face"), QPen(dark_ ? QColor("#d7bfa6") : kWall(), 2.5), {}},
      {reachLabel(reachRadii()), QPen(kReach(), 1.4, Qt::DashLine), {}}};
  for (const KeptRun& k : runs_)
    if (k.visible && !k.path.isEmpty()) entries.push_back({k.name, QPen(k.colour, 1.6), {}});
  const QFontMetricsF fm(labelFont());
  const double row = fm.height() + 4, right = target.width() - kRight;
  double x = kLeft, y = kTop / 2;
  for (LegendEntry& e : entries) {
    const double w = 27 + fm.horizontalAdvance(e.name);
    if (x > kLeft && x + w > right) x = kLeft, y += row;  // the next row
    e.at = QPointF(x, y);
    x += w + 16;
  }
  return entries;
}

QRectF XyPathPlot::plotArea(const QRectF& target) const {
  const double legend_bottom = legend(target).back().at.y();  // the last row's line
  return target.adjusted(kLeft, legend_bottom + kTop / 2, -kRight, -kBottom);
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
  for (const KeptRun& k : runs_)
    if (k.visible)
      for (QPointF p : k.path) grow(p);
  const double r = sc_.arm.l1 + sc_.arm.l2;
  if (whole_ || x0 > x1) {
    grow({-r, -r});
    grow({r, r});
  }
  // With a margin, out to a round grid: the view changes in steps as the path grows, not at
  // every frame (a steadier picture, and the widget's layer of strokes stays valid).
  const double span = std::max({x1 - x0, y1 - y0, kMinSpan});
  const double margin = 0.06 * span, g = niceStep(span / 4);
  QRectF b(QPointF(std::floor((x0 - margin) / g) * g, std::floor((y0 - margin) / g) * g),
           QPointF(std::ceil((x1 + margin) / g) * g, std::ceil((y1 + margin) / g) * g));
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
  // Bottom right, below the tick labels and clear of the legend.
  const QSize box = whole_box_->sizeHint();
  whole_box_->move(int(width() - box.width() - kRight), height() - box.height() - 2);
  paint(p, QRectF(rect()), /*layer=*/true);
}

// ---------------------------------------------------------------------------------------------
// The paths

namespace {
struct TrackStyle {
  XyPathPlot::Track track;
  QColor colour;
  double width;
};
// Pd and Pr one pixel wide: Qt's raster engine has a fast path for those (many times faster than
// a wider antialiased stroke); X wider, so it reads as the path. Pd under Pr under X.
constexpr int kTracks = 3;
TrackStyle trackStyle(int i, bool dark) {
  using namespace colours;
  if (i == 0) return {XyPathPlot::Track::kPd, kDesired, 1.0};
  if (i == 1) return {XyPathPlot::Track::kPr, kModified, 1.0};
  return {XyPathPlot::Track::kX, dark ? QColor("#d5d8dc") : kActual, 2.0};
}
}  // namespace

QPointF XyPathPlot::at(const Sample& s, Track which) {
  return which == Track::kX ? s.x : which == Track::kPd ? s.pd : s.pr;
}

void XyPathPlot::strokeKept(QPainter& p, QPointF origin, const ViewTransform& v,
                            std::array<size_t, 3>& last) const {
  if (kept_.empty()) return;
  for (int k = 0; k < kTracks; ++k) {
    const TrackStyle st = trackStyle(k, dark_);
    // From the last point drawn, the kept samples at least kMinPixels on from the one before.
    QPolygonF poly;
    poly << origin + v.toScreen(at(kept_[last[k]], st.track));
    for (size_t i = last[k] + 1; i < kept_.size(); ++i) {
      const QPointF q = origin + v.toScreen(at(kept_[i], st.track));
      if (distance(q, poly.back()) < kMinPixels) continue;
      poly << q;
      last[k] = i;
    }
    if (poly.size() < 2) continue;
    p.setPen(QPen(st.colour, st.width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.drawPolyline(poly);
  }
}

void XyPathPlot::strokeTail(QPainter& p, QPointF origin, const ViewTransform& v,
                            const std::array<size_t, 3>& last) const {
  if (!have_latest_) return;
  for (int k = 0; k < kTracks; ++k) {
    const TrackStyle st = trackStyle(k, dark_);
    QPolygonF poly;
    if (!kept_.empty())
      for (size_t i = last[k]; i < kept_.size(); ++i)
        poly << origin + v.toScreen(at(kept_[i], st.track));
    poly << origin + v.toScreen(at(latest_, st.track));
    p.setPen(QPen(st.colour, st.width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    if (poly.size() > 1) p.drawPolyline(poly);
    p.setBrush(st.colour);
    p.drawEllipse(poly.back(), 3.5, 3.5);
    p.setBrush(Qt::NoBrush);
  }
}

void XyPathPlot::updateLayer(const QRectF& area, const ViewTransform& v, qreal dpr) const {
  const QSize size = (area.size() * dpr).toSize();
  Layer& l = layer_;
  if (l.image.size() != size || l.scale != v.scale || l.center != v.center || l.dark != dark_ ||
      l.generation != generation_ || l.drawn > kept_.size()) {
    l.image = QImage(size, QImage::Format_ARGB32_Premultiplied);
    l.image.setDevicePixelRatio(dpr);
    l.image.fill(Qt::transparent);
    l.scale = v.scale;
    l.center = v.center;
    l.dark = dark_;
    l.generation = generation_;
    l.drawn = 0;
    l.last = {0, 0, 0};
  }
  if (l.drawn == kept_.size()) return;
  QPainter lp(&l.image);
  lp.setRenderHint(QPainter::Antialiasing, qEnvironmentVariableIsEmpty("IMPLAB_NO_AA"));
  strokeKept(lp, QPointF(0, 0), v, l.last);
  l.drawn = kept_.size();
}

void XyPathPlot::renderTo(QPainter* painter, const QRectF& target, double scale) const {
  if (!(scale > 0.0) || scale == 1.0) return paint(*painter, target, /*layer=*/false);
  painter->save();
  painter->translate(target.topLeft());
  painter->scale(scale, scale);
  paint(*painter, QRectF(0, 0, target.width() / scale, target.height() / scale), false);
  painter->restore();
}

void XyPathPlot::paint(QPainter& p, const QRectF& target, bool layer) const {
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
  const QFont small = labelFont();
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
    p.setPen(QPen(dark_ ? QColor("#d7bfa6") : kWall(), 2.5));
    p.drawLine(screen(face.p1()), screen(face.p2()));
  }
  // Reach circles around the base.
  p.setPen(QPen(kReach(), 1.4, Qt::DashLine));
  const QPointF base = screen({0, 0});
  for (double r : reachRadii()) p.drawEllipse(base, r * v.scale, r * v.scale);
  p.setPen(QPen(kReach(), 1.4));
  p.drawLine(base - QPointF(5, 0), base + QPointF(5, 0));
  p.drawLine(base - QPointF(0, 5), base + QPointF(0, 5));

  // The kept runs' paths under the live ones.
  for (const KeptRun& k : runs_) {
    if (!k.visible || k.path.size() < 2) continue;
    QPolygonF line;
    line.reserve(k.path.size());
    for (const QPointF& q : k.path) line << screen(q);
    p.setPen(QPen(k.colour, 1.6, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.drawPolyline(line);
  }
  // The paths, Pd under Pr under X: the widget keeps what it drew in a layer and strokes only
  // the new samples; an export strokes them all.
  if (layer) {
    updateLayer(area, v, devicePixelRatioF());
    p.drawImage(area.topLeft(), layer_.image);
    strokeTail(p, area.topLeft(), v, layer_.last);
  } else {
    std::array<size_t, 3> last{0, 0, 0};
    strokeKept(p, area.topLeft(), v, last);
    strokeTail(p, area.topLeft(), v, last);
  }
  p.setClipping(false);
  p.setPen(QPen(fg, 1));
  p.drawRect(area);

  // Legend, above the plot area.
  for (const LegendEntry& e : legend(target)) {
    const QPointF at = target.topLeft() + e.at;
    p.setPen(e.pen);
    p.drawLine(at, at + QPointF(22, 0));
    p.setPen(fg);
    p.drawText(at + QPointF(27, fm.ascent() / 2 - 1), e.name);
  }
  p.restore();
}

}  // namespace implab::ui
