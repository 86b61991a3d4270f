// World (metres, Y up) ↔ screen (pixels, Y down) for the arm view: a centre and a scale.
#pragma once

#include <QPointF>
#include <QSizeF>
#include <algorithm>

namespace implab::ui {

struct ViewTransform {
  QPointF center{0.04, -0.02};  // world point at the widget's centre [m]
  double scale = 1000.0;        // [px/m]
  QSizeF size{800, 600};        // widget size [px]

  QPointF toScreen(QPointF w) const {
    return {size.width() / 2 + (w.x() - center.x()) * scale,
            size.height() / 2 - (w.y() - center.y()) * scale};
  }
  QPointF toWorld(QPointF s) const {
    return {center.x() + (s.x() - size.width() / 2) / scale,
            center.y() - (s.y() - size.height() / 2) / scale};
  }
  // Zooms by factor, keeping the world point under `screen` where it is.
  void zoomAt(QPointF screen, double factor) {
    const QPointF before = toWorld(screen);
    scale = std::clamp(scale * factor, 50.0, 1e6);
    const QPointF after = toWorld(screen);
    center += before - after;
  }
  // Fits a world rectangle [x0, x1] × [y0, y1] into the widget.
  void fit(double x0, double x1, double y0, double y1) {
    center = {(x0 + x1) / 2, (y0 + y1) / 2};
    scale = std::min(size.width() / (x1 - x0), size.height() / (y1 - y0));
  }
};

}  // namespace implab::ui
