#include "sweep_map_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <vector>

#include "display_unit.h"

namespace implab::ui {

namespace {
// Theory's lines: the first dashed (8 px dashes, 5 px gaps), the second dotted (3 px, 4 px apart),
// at any pen width (Qt counts a dash pattern in pen widths), so the halo under a line and the
// legend's swatch have the line's own dashes.
QPen boundaryPen(size_t b, const QColor& colour, double width) {
  QPen pen(colour, width, Qt::CustomDashLine, Qt::FlatCap, Qt::RoundJoin);
  const double dash = b % 2 == 0 ? 8.0 : 3.0, gap = b % 2 == 0 ? 5.0 : 4.0;
  pen.setDashPattern({dash / width, gap / width});
  return pen;
}

// A contour comes as one piece per grid cell; joined into polylines (ends meeting within 0.01 px),
// its dash pattern runs along the whole line instead of starting again in every cell, where
// pieces shorter than a dash drew it solid.
std::vector<QPolygonF> joinPieces(const std::vector<QLineF>& pieces) {
  using Key = std::pair<long long, long long>;
  auto key = [](const QPointF& q) {
    return Key(std::llround(q.x() * 100), std::llround(q.y() * 100));
  };
  std::map<Key, std::vector<size_t>> at_end;
  for (size_t i = 0; i < pieces.size(); ++i) {
    at_end[key(pieces[i].p1())].push_back(i);
    at_end[key(pieces[i].p2())].push_back(i);
  }
  std::vector<bool> used(pieces.size(), false);
  // The next unused piece touching q, and its far end; false when none.
  auto next = [&](const QPointF& q, QPointF* far) {
    for (size_t j : at_end[key(q)]) {
      if (used[j]) continue;
      used[j] = true;
      *far = key(pieces[j].p1()) == key(q) ? pieces[j].p2() : pieces[j].p1();
      return true;
    }
    return false;
  };
  std::vector<QPolygonF> lines;
  for (size_t i = 0; i < pieces.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    std::deque<QPointF> line{pieces[i].p1(), pieces[i].p2()};
    QPointF far;
    while (next(line.back(), &far)) line.push_back(far);
    while (next(line.front(), &far)) line.push_front(far);
    lines.emplace_back(QList<QPointF>(line.begin(), line.end()));
  }
  return lines;
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Viridis at eleven stops (matplotlib's table, sampled): sequential and colour-blind safe.
const QColor kViridis[] = {QColor(68, 1, 84),    QColor(72, 36, 117),  QColor(65, 68, 135),
                           QColor(53, 95, 141),  QColor(42, 120, 142), QColor(33, 145, 140),
                           QColor(34, 168, 132), QColor(68, 191, 112), QColor(122, 209, 81),
                           QColor(189, 223, 38), QColor(253, 231, 37)};
const QColor kDiverged(26, 26, 26), kRefused(200, 200, 200), kNoValue(255, 255, 255),
    kPending(242, 243, 244), kText(33, 37, 41), kFrame(90, 90, 90);

QColor viridis(double s) {
  s = std::clamp(s, 0.0, 1.0) * 10.0;
  const int i = std::min(9, int(s));
  const double f = s - i;
  const QColor &a = kViridis[i], &b = kViridis[i + 1];
  return QColor::fromRgbF(a.redF() + f * (b.redF() - a.redF()),
                          a.greenF() + f * (b.greenF() - a.greenF()),
                          a.blueF() + f * (b.blueF() - a.blueF()));
}

double toCoord(double v, bool log) { return log ? std::log10(v) : v; }
double fromCoord(double c, bool log) { return log ? std::pow(10.0, c) : c; }

QString label(double v) {
  if (v == 0.0) return "0";
  QString s = QString::number(v, 'g', 3);
  s.replace("e+0", "e").replace("e+", "e").replace("e-0", "e-");
  return s;
}

// Round numbers for an axis over [lo, hi]: 1-2-5 steps, or decades on a log axis.
std::vector<double> ticks(double lo, double hi, bool log) {
  std::vector<double> out;
  if (!(hi > lo)) return out;
  if (log) {
    const double decades = std::log10(hi / lo);
    const double mult[] = {1, 2, 5};
    for (int e = int(std::floor(std::log10(lo))); e <= int(std::ceil(std::log10(hi))); ++e)
      for (double m : mult) {
        if (decades > 2.5 && m != 1) continue;
        const double v = m * std::pow(10.0, e);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) out.push_back(v);
      }
    return out;
  }
  const double raw = (hi - lo) / 6.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5   ? mag
                      : raw / mag < 3.5 ? 2 * mag
                      : raw / mag < 7.5 ? 5 * mag
                                        : 10 * mag;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return out;
}

// The extent of an axis in value units: half a cell beyond the first and last centres.
std::pair<double, double> extent(const MapAxis& a) {
  const auto [mn, mx] = std::minmax_element(a.values.begin(), a.values.end());
  const double n = double(a.values.size());
  const double c0 = toCoord(*mn, a.log), c1 = toCoord(*mx, a.log);
  const double half = n > 1 ? 0.5 * (c1 - c0) / (n - 1) : (a.log ? 0.5 : 0.5 * std::abs(c0) + 0.5);
  return {fromCoord(c0 - half, a.log), fromCoord(c1 + half, a.log)};
}

void drawText(QPainter& p, const QRectF& r, int flags, const QString& s) {
  p.drawText(r, flags, s);
}
// A refused cell: grey with diagonal lines, drawn as lines (SVG has no Qt pattern brushes).
void hatch(QPainter& p, const QRectF& r) {
  p.save();
  p.fillRect(r, kRefused);
  p.setClipRect(r);
  p.setPen(QPen(QColor(120, 120, 120), 1.0));
  const double step = std::max(4.0, std::min(r.width(), r.height()) / 3.0);
  for (double d = -r.height(); d < r.width(); d += step)
    p.drawLine(QPointF(r.left() + d, r.bottom()), QPointF(r.left() + d + r.height(), r.top()));
  p.restore();
}
}  // namespace

SweepMapView::SweepMapView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(360, 300);
}

void SweepMapView::setAxes(const MapAxis& x, const MapAxis& y) {
  x_ = x;
  y_ = y;
  clearCells();
}

void SweepMapView::setMetric(const QString& name, const QString& unit) {
  metric_ = name;
  unit_ = unit;
  image_valid_ = false;
  update();
}

void SweepMapView::clearCells() {
  cells_.assign(size_t(std::max(0, nx() * ny())), Cell{});
  done_ = 0;
  image_valid_ = false;
  update();
}

void SweepMapView::setCell(int ix, int iy, RunStatus status, double value) {
  if (ix < 0 || ix >= nx() || iy < 0 || iy >= ny()) return;
  Cell& c = cells_[size_t(iy * nx() + ix)];
  if (!c.done) ++done_;
  c = {true, status, value};
  image_valid_ = false;
  update();
}

void SweepMapView::setBasePoint(std::optional<QPointF> p) {
  base_ = p;
  update();
}

void SweepMapView::setLivePoint(std::optional<QPointF> p) {
  live_ = p;
  update();
}

void SweepMapView::setBoundaries(std::vector<TheoryBoundary> b) {
  boundaries_ = std::move(b);
  update();
}

void SweepMapView::range(double* lo, double* hi) const {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (const Cell& c : cells_)
    if (c.done && c.status == RunStatus::kOk && std::isfinite(c.value))
      *lo = std::min(*lo, c.value), *hi = std::max(*hi, c.value);
  if (!std::isfinite(*lo)) *lo = 0.0, *hi = 1.0;
  if (*hi <= *lo) *hi = *lo + (std::abs(*lo) > 0 ? 0.01 * std::abs(*lo) : 1.0);
}

QColor SweepMapView::colourFor(double v, double lo, double hi) const {
  return viridis((v - lo) / (hi - lo));
}

double SweepMapView::cellCoord(const MapAxis& a, double v) {
  const auto& vs = a.values;
  const size_t n = vs.size();
  if (n == 0 || !std::isfinite(v) || (a.log && v <= 0.0)) return kNaN;
  if (n == 1) return vs[0] == v ? 0.5 : kNaN;
  const bool up = vs.back() >= vs.front();
  const double c = toCoord(v, a.log);
  auto cc = [&](size_t i) { return toCoord(vs[i], a.log); };
  // The segment between centres i and i+1 that holds c (the end segments extrapolate).
  size_t i = 0;
  while (i + 2 < n && (up ? c > cc(i + 1) : c < cc(i + 1))) ++i;
  const double d = cc(i + 1) - cc(i);
  if (d == 0.0) return kNaN;
  return i + 0.5 + (c - cc(i)) / d;
}

void SweepMapView::rebuildImage() const {
  if (image_valid_) return;
  double lo, hi;
  range(&lo, &hi);
  image_ = QImage(std::max(1, nx()), std::max(1, ny()), QImage::Format_ARGB32);
  image_.fill(Qt::transparent);
  for (int iy = 0; iy < ny(); ++iy)
    for (int ix = 0; ix < nx(); ++ix) {
      const Cell& c = cells_[size_t(iy * nx() + ix)];
      if (c.done && c.status == RunStatus::kOk && std::isfinite(c.value))
        image_.setPixelColor(ix, ny() - 1 - iy, colourFor(c.value, lo, hi));
    }
  image_valid_ = true;
}

SweepMapView::Layout SweepMapView::layoutFor(const QRectF& r) const {
  Layout l;
  const double title_h = 26, legend_h = 40, left = 88, bottom = 46, right = oneKey() ? 16 : 96;
  l.title = QRectF(r.left(), r.top(), r.width(), title_h);
  l.legend = QRectF(r.left() + 8, r.bottom() - legend_h, r.width() - 16, legend_h);
  l.plot = QRectF(r.left() + left, r.top() + title_h + 8, r.width() - left - right,
                  r.height() - title_h - 8 - bottom - legend_h);
  if (!oneKey()) l.bar = QRectF(l.plot.right() + 18, l.plot.top() + 18, 16, l.plot.height() - 18);
  return l;
}

void SweepMapView::paintMap(QPainter& p, const QRectF& r) const {
  p.save();
  p.fillRect(r, Qt::white);
  p.setRenderHint(QPainter::Antialiasing);
  QFont f = p.font();
  f.setPointSizeF(9.0);
  p.setFont(f);
  const Layout l = layoutFor(r);
  if (x_.values.empty() || l.plot.width() < 20 || l.plot.height() < 20) {
    p.setPen(kText);
    drawText(p, r, Qt::AlignCenter, tr("Choose the parameters and press Run sweep"));
    p.restore();
    return;
  }
  double lo, hi;
  range(&lo, &hi);
  QFont tf = f;
  tf.setPointSizeF(10.5);
  tf.setBold(true);
  p.setFont(tf);
  p.setPen(kText);
  const QString title =
      title_.isEmpty() ? QString("%1 [%2]").arg(metric_, unit_.isEmpty() ? "-" : unit_) : title_;
  drawText(p, l.title, Qt::AlignCenter, title);
  p.setFont(f);
  if (oneKey())
    paintLine(p, l, lo, hi);
  else
    paintHeatmap(p, l, lo, hi);
  paintLegend(p, l.legend);
  p.restore();
}

void SweepMapView::paintHeatmap(QPainter& p, const Layout& l, double lo, double hi) const {
  rebuildImage();
  const QRectF& plot = l.plot;
  const double cw = plot.width() / nx(), ch = plot.height() / ny();
  p.fillRect(plot, kPending);
  p.save();
  p.setRenderHint(QPainter::SmoothPixmapTransform, false);
  p.drawImage(plot, image_);
  p.restore();
  // Cells without a colour: drawn apart, by shape as well as shade.
  for (int iy = 0; iy < ny(); ++iy)
    for (int ix = 0; ix < nx(); ++ix) {
      const Cell& c = cells_[size_t(iy * nx() + ix)];
      if (!c.done || (c.status == RunStatus::kOk && std::isfinite(c.value))) continue;
      const QRectF cell(plot.left() + ix * cw, plot.bottom() - (iy + 1) * ch, cw, ch);
      const double m = std::min(cw, ch) * 0.22;
      if (c.status == RunStatus::kDiverged) {
        p.fillRect(cell, kDiverged);
        p.setPen(QPen(Qt::white, std::max(1.0, std::min(cw, ch) * 0.08)));
        p.drawLine(cell.topLeft() + QPointF(m, m), cell.bottomRight() - QPointF(m, m));
        p.drawLine(cell.topRight() + QPointF(-m, m), cell.bottomLeft() + QPointF(m, -m));
      } else if (c.status == RunStatus::kRefused) {
        hatch(p, cell);
      } else {
        p.fillRect(cell, kNoValue);
        p.setBrush(QColor(120, 120, 120));
        p.setPen(Qt::NoPen);
        p.drawEllipse(cell.center(), m * 0.5, m * 0.5);
      }
    }
  if (hover_) {
    p.setPen(QPen(Qt::white, 2));
    p.setBrush(Qt::NoBrush);
    p.drawRect(
        QRectF(plot.left() + hover_->x() * cw, plot.bottom() - (hover_->y() + 1) * ch, cw, ch));
  }
  // Theory's lines, in cell coordinates.
  auto toScreen = [&](double x, double y) {
    return QPointF(plot.left() + cellCoord(x_, x) * cw, plot.bottom() - cellCoord(y_, y) * ch);
  };
  p.save();
  p.setClipRect(plot);
  for (size_t b = 0; b < boundaries_.size(); ++b) {
    std::vector<QLineF> pieces;
    for (const ContourSegment& s : boundaries_[b].segments)
      pieces.emplace_back(toScreen(s.x0, s.y0), toScreen(s.x1, s.y1));
    const std::vector<QPolygonF> lines = joinPieces(pieces);
    for (int pass = 0; pass < 2; ++pass) {  // a dark halo under a white line reads on any colour
      p.setPen(boundaryPen(b, pass == 0 ? QColor(0, 0, 0, 170) : QColor(Qt::white),
                           pass == 0 ? 4.0 : 2.0));
      for (const QPolygonF& line : lines) p.drawPolyline(line);
    }
  }
  auto marker = [&](const std::optional<QPointF>& pt, bool ring) {
    if (!pt) return;
    const QPointF c = toScreen(pt->x(), pt->y());
    if (!std::isfinite(c.x()) || !std::isfinite(c.y())) return;
    p.setBrush(Qt::NoBrush);
    for (int pass = 0; pass < 2; ++pass) {
      p.setPen(QPen(pass == 0 ? Qt::black : Qt::white, pass == 0 ? 4.5 : 2.0));
      if (ring)
        p.drawEllipse(c, 7, 7);
      else {
        p.drawLine(c + QPointF(-9, 0), c + QPointF(9, 0));
        p.drawLine(c + QPointF(0, -9), c + QPointF(0, 9));
      }
    }
  };
  marker(base_, true);
  marker(live_, false);
  p.restore();
  p.setPen(kFrame);
  p.setBrush(Qt::NoBrush);
  p.drawRect(plot);
  paintAxis(p, plot, x_, true);
  paintAxis(p, plot, y_, false);
  paintColourBar(p, l.bar, lo, hi);
}

void SweepMapView::paintLine(QPainter& p, const Layout& l, double lo, double hi) const {
  const QRectF& plot = l.plot;
  const double cw = plot.width() / nx();
  const double pad = 0.06 * (hi - lo);
  const double ylo = lo - pad, yhi = hi + pad;
  auto ys = [&](double v) { return plot.bottom() - (v - ylo) / (yhi - ylo) * plot.height(); };
  p.setPen(QColor(230, 230, 230));
  for (double t : ticks(ylo, yhi, false))
    p.drawLine(QPointF(plot.left(), ys(t)), QPointF(plot.right(), ys(t)));
  QPainterPath path;
  bool pen_down = false;
  for (int ix = 0; ix < nx(); ++ix) {
    const Cell& c = cells_[size_t(ix)];
    const bool has = c.done && c.status == RunStatus::kOk && std::isfinite(c.value);
    const QPointF pt(plot.left() + (ix + 0.5) * cw, has ? ys(c.value) : plot.bottom() - 8);
    if (has) {
      pen_down ? path.lineTo(pt) : path.moveTo(pt);
      pen_down = true;
    } else {
      pen_down = false;
    }
  }
  p.setPen(QPen(viridis(0.25), 2.0));
  p.setBrush(Qt::NoBrush);
  p.drawPath(path);
  for (int ix = 0; ix < nx(); ++ix) {
    const Cell& c = cells_[size_t(ix)];
    if (!c.done) continue;
    const double x = plot.left() + (ix + 0.5) * cw;
    if (c.status == RunStatus::kOk && std::isfinite(c.value)) {
      p.setPen(Qt::NoPen);
      p.setBrush(viridis(0.25));
      p.drawEllipse(QPointF(x, ys(c.value)), 3.2, 3.2);
    } else if (c.status == RunStatus::kDiverged) {
      p.setPen(QPen(kDiverged, 2.0));
      const QPointF b(x, plot.bottom() - 8);
      p.drawLine(b + QPointF(-5, -5), b + QPointF(5, 5));
      p.drawLine(b + QPointF(-5, 5), b + QPointF(5, -5));
    } else {
      p.setPen(QPen(QColor(120, 120, 120), 1.0));
      p.setBrush(c.status == RunStatus::kRefused ? QBrush(kRefused) : QBrush(kNoValue));
      p.drawRect(QRectF(x - 4, plot.bottom() - 12, 8, 8));
    }
  }
  if (base_) {
    const double c = cellCoord(x_, base_->x());
    if (std::isfinite(c)) {
      p.setPen(QPen(kText, 1.2, Qt::DashLine));
      p.drawLine(QPointF(plot.left() + c * cw, plot.top()),
                 QPointF(plot.left() + c * cw, plot.bottom()));
    }
  }
  p.setPen(kFrame);
  p.setBrush(Qt::NoBrush);
  p.drawRect(plot);
  paintAxis(p, plot, x_, true);
  // The metric's axis.
  p.setPen(kText);
  for (double t : ticks(ylo, yhi, false)) {
    p.drawLine(QPointF(plot.left() - 4, ys(t)), QPointF(plot.left(), ys(t)));
    drawText(p, QRectF(plot.left() - 70, ys(t) - 8, 62, 16), Qt::AlignRight | Qt::AlignVCenter,
             label(t));
  }
  p.save();
  p.translate(plot.left() - 74, plot.center().y());
  p.rotate(-90);
  drawText(p, QRectF(-plot.height() / 2, -8, plot.height(), 16), Qt::AlignCenter,
           QString("%1 [%2]").arg(metric_, unit_.isEmpty() ? "-" : unit_));
  p.restore();
}

void SweepMapView::paintAxis(QPainter& p, const QRectF& plot, const MapAxis& a,
                             bool horizontal) const {
  const int n = int(a.values.size());
  const double len = horizontal ? plot.width() : plot.height();
  auto pos = [&](double cell) {
    return horizontal ? plot.left() + cell / n * len : plot.bottom() - cell / n * len;
  };
  std::vector<double> tv;
  const auto [e0, e1] = extent(a);
  const bool even = n >= 2;
  if (even) tv = ticks(std::min(e0, e1), std::max(e0, e1), a.log);
  if (tv.size() < 2) tv = a.values;  // few or odd values: label each
  p.setPen(kText);
  for (double v : tv) {
    const double c = cellCoord(a, v);
    if (!std::isfinite(c) || c < -1e-6 || c > n + 1e-6) continue;
    const double s = pos(c);
    if (horizontal) {
      p.drawLine(QPointF(s, plot.bottom()), QPointF(s, plot.bottom() + 4));
      drawText(p, QRectF(s - 40, plot.bottom() + 5, 80, 14), Qt::AlignHCenter | Qt::AlignTop,
               label(v));
    } else {
      p.drawLine(QPointF(plot.left() - 4, s), QPointF(plot.left(), s));
      drawText(p, QRectF(plot.left() - 70, s - 8, 62, 16), Qt::AlignRight | Qt::AlignVCenter,
               label(v));
    }
  }
  const QString name =
      QString("%1 [%2]%3")
          .arg(a.key, a.unit.isEmpty() ? "-" : a.unit, a.log ? tr(", log") : QString());
  if (horizontal) {
    drawText(p, QRectF(plot.left(), plot.bottom() + 22, plot.width(), 16), Qt::AlignCenter, name);
  } else {
    p.save();
    p.translate(plot.left() - 74, plot.center().y());
    p.rotate(-90);
    drawText(p, QRectF(-plot.height() / 2, -8, plot.height(), 16), Qt::AlignCenter, name);
    p.restore();
  }
}

void SweepMapView::paintColourBar(QPainter& p, const QRectF& bar, double lo, double hi) const {
  QLinearGradient g(bar.bottomLeft(), bar.topLeft());
  for (int i = 0; i <= 10; ++i) g.setColorAt(i / 10.0, kViridis[i]);
  p.fillRect(bar, g);
  p.setPen(kFrame);
  p.drawRect(bar);
  p.setPen(kText);
  drawText(p, QRectF(bar.left() - 40, bar.top() - 20, 110, 16), Qt::AlignCenter,
           unit_.isEmpty() ? QStringLiteral("-") : unit_);
  for (double t : ticks(lo, hi, false)) {
    const double y = bar.bottom() - (t - lo) / (hi - lo) * bar.height();
    p.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + 4, y));
    drawText(p, QRectF(bar.right() + 6, y - 8, 60, 16), Qt::AlignLeft | Qt::AlignVCenter, label(t));
  }
}

void SweepMapView::paintLegend(QPainter& p, const QRectF& box) const {
  int diverged = 0, refused = 0, empty = 0, not_run = 0;
  for (const Cell& c : cells_) {
    if (!c.done) {
      ++not_run;
      continue;
    }
    if (c.status == RunStatus::kDiverged)
      ++diverged;
    else if (c.status == RunStatus::kRefused)
      ++refused;
    else if (!std::isfinite(c.value))
      ++empty;
  }
  double x = box.left(), y = box.top() + 12;
  const double s = 12;
  auto item = [&](const QString& text, auto draw) {
    const double needed = s + 4 + p.fontMetrics().horizontalAdvance(text) + 6;
    if (x > box.left() && x + needed > box.right()) {  // onto the next row: nothing cut off
      x = box.left();
      y += 18;
    }
    const QRectF sw(x, y - s / 2, s, s);
    draw(sw);
    p.setPen(kText);
    const double w = p.fontMetrics().horizontalAdvance(text) + 6;
    drawText(p, QRectF(x + s + 4, y - 8, w, 16), Qt::AlignLeft | Qt::AlignVCenter, text);
    x += s + 4 + w + 14;
  };
  item(tr("diverged (%1)").arg(diverged), [&](const QRectF& r) {
    p.fillRect(r, kDiverged);
    p.setPen(QPen(Qt::white, 1.5));
    p.drawLine(r.topLeft() + QPointF(3, 3), r.bottomRight() - QPointF(3, 3));
    p.drawLine(r.topRight() + QPointF(-3, 3), r.bottomLeft() + QPointF(3, -3));
  });
  item(tr("refused (%1)").arg(refused), [&](const QRectF& r) { hatch(p, r); });
  if (not_run > 0)  // cancelled, or still running
    item(tr("not run (%1)").arg(not_run), [&](const QRectF& r) {
      p.setPen(QColor(170, 170, 170));
      p.setBrush(kPending);
      p.drawRect(r);
    });
  item(tr("no value (%1)").arg(empty), [&](const QRectF& r) {
    p.setPen(QColor(120, 120, 120));
    p.setBrush(kNoValue);
    p.drawRect(r);
    p.setBrush(QColor(120, 120, 120));
    p.drawEllipse(r.center(), 1.8, 1.8);
  });
  if (base_)  // as the plot marks it: a ring on a map, a dashed vertical line on a line plot
    item(tr("base scenario"), [&](const QRectF& r) {
      p.setBrush(Qt::NoBrush);
      if (oneKey()) {
        p.setPen(QPen(kText, 1.2, Qt::DashLine));
        p.drawLine(QPointF(r.center().x(), r.top() - 1), QPointF(r.center().x(), r.bottom() + 1));
        return;
      }
      p.setPen(QPen(Qt::black, 1.6));
      p.drawEllipse(r.center(), 5, 5);
    });
  if (live_ && !oneKey())
    item(tr("live"), [&](const QRectF& r) {
      p.setPen(QPen(Qt::black, 1.6));
      p.drawLine(QPointF(r.left(), r.center().y()), QPointF(r.right(), r.center().y()));
      p.drawLine(QPointF(r.center().x(), r.top()), QPointF(r.center().x(), r.bottom()));
    });
  for (size_t b = 0; b < boundaries_.size() && !oneKey(); ++b) {
    if (boundaries_[b].segments.empty()) continue;
    item(QString::fromStdString(boundaries_[b].name), [&](const QRectF& r) {
      p.setPen(boundaryPen(b, Qt::black, 1.8));
      p.drawLine(QPointF(r.left() - 3, r.center().y()), QPointF(r.right() + 1, r.center().y()));
    });
  }
}

std::optional<QPoint> SweepMapView::cellAt(QPointF pos) const {
  if (x_.values.empty()) return std::nullopt;
  const QRectF plot = layoutFor(QRectF(rect())).plot;
  if (!plot.contains(pos)) return std::nullopt;
  const int ix = std::clamp(int((pos.x() - plot.left()) / plot.width() * nx()), 0, nx() - 1);
  const int iy =
      oneKey() ? 0 : std::clamp(int((plot.bottom() - pos.y()) / plot.height() * ny()), 0, ny() - 1);
  return QPoint(ix, iy);
}

void SweepMapView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  paintMap(p, QRectF(rect()));
}

void SweepMapView::mouseMoveEvent(QMouseEvent* e) {
  const auto c = cellAt(e->position());
  if (c != hover_) {
    hover_ = c;
    update();
    emit cellHovered(c ? c->x() : -1, c ? c->y() : -1);
  }
}

void SweepMapView::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton) return;
  if (const auto c = cellAt(e->position())) emit cellClicked(c->x(), c->y());
}

void SweepMapView::leaveEvent(QEvent*) {
  if (hover_) {
    hover_.reset();
    update();
    emit cellHovered(-1, -1);
  }
}

MapAxis mapAxisOf(const SweepAxis& a) {
  MapAxis m;
  m.key = QString::fromStdString(a.key);
  if (const ParamKey* k = findParameterKey(a.key)) m.unit = displayUnit(k->unit);
  m.log = a.kind == AxisKind::kLog;
  for (long i = 0; i < a.size(); ++i) {
    const nlohmann::json v = a.value(i);
    m.values.push_back(v.is_number() ? v.get<double>() : kNaN);
  }
  return m;
}

double axisNumber(const Scenario& sc, const std::string& key) {
  const ParamKey* k = findParameterKey(key);
  if (!k) return kNaN;
  const nlohmann::json v = getParameter(sc, *k);
  if (v.is_number()) return v.get<double>();
  if (v.is_array() && !v.empty() && v[0].is_number()) return v[0].get<double>();
  return kNaN;
}

namespace {
const MetricColumn* column(const std::string& name) {
  for (const MetricColumn& c : metricColumns())
    if (name == c.name) return &c;
  return nullptr;
}
}  // namespace

void showSweep(SweepMapView& view, const SweepSpec& spec, const std::string& metric) {
  const bool two = spec.axes.size() == 2;
  const MapAxis x = mapAxisOf(spec.axes.back());
  const MapAxis y = two ? mapAxisOf(spec.axes.front()) : MapAxis{};
  view.setAxes(x, y);
  const MetricColumn* c = column(metric);
  view.setMetric(QString::fromStdString(metric), c ? QString::fromUtf8(c->unit) : QString());
  const double bx = axisNumber(spec.base, spec.axes.back().key);
  const double by = two ? axisNumber(spec.base, spec.axes.front().key) : 0.0;
  view.setBasePoint(QPointF(bx, by));
  view.setBoundaries(two ? theoryBoundaries(spec.base, spec.axes.back().key, x.values,
                                            spec.axes.front().key, y.values, x.log, y.log)
                         : std::vector<TheoryBoundary>{});
}

void setSweepRow(SweepMapView& view, const SweepSpec& spec, const SweepRow& row,
                 const std::string& metric) {
  const long nx = spec.axes.back().size();
  const auto v = metricValue(row.metrics, metric);
  view.setCell(int(row.run % nx), int(row.run / nx), row.metrics.status, v ? *v : kNaN);
}

}  // namespace implab::ui
