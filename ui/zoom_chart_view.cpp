#include "zoom_chart_view.h"

#include <QMouseEvent>
#include <QWheelEvent>
#include <QtCharts/QValueAxis>

#include "chart_style.h"

namespace implab::ui {

ZoomChartView::ZoomChartView(QChart* c, QWidget* parent) : QChartView(c, parent) {
  setRenderHint(QPainter::Antialiasing, qEnvironmentVariableIsEmpty("IMPLAB_NO_AA"));
  setMinimumHeight(150);
}

void ZoomChartView::setInteractive(bool on) {
  interactive_ = on;
  setRubberBand(on ? QChartView::RectangleRubberBand : QChartView::NoRubberBand);
  if (!on) resetZoom(chart());
}

void ZoomChartView::viewChanged() {
  if (on_view_changed_) on_view_changed_();
}

void ZoomChartView::wheelEvent(QWheelEvent* e) {
  if (!interactive_) return;
  chart()->zoom(e->angleDelta().y() > 0 ? 1.25 : 0.8);
  niceTicks();
  viewChanged();
}

// Shift+drag or the middle button pans; a plain drag draws the zoom rectangle.
void ZoomChartView::mousePressEvent(QMouseEvent* e) {
  panning_ =
      interactive_ && (e->button() == Qt::MiddleButton ||
                       (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier)));
  last_ = e->position();
  if (!panning_) QChartView::mousePressEvent(e);
}

void ZoomChartView::mouseMoveEvent(QMouseEvent* e) {
  if (!panning_) return QChartView::mouseMoveEvent(e);
  const QPointF d = e->position() - last_;
  if (d.isNull()) return;
  // Qt's scroll leaves a chart unzoomed, so the next frame's refresh put the data's range back and
  // a reset had nothing to restore. A zoom into the whole plot area first marks the view as the
  // user's, with the range it had, which the reset then restores.
  if (!chart()->isZoomed()) chart()->zoomIn(chart()->plotArea());
  chart()->scroll(-d.x(), d.y());
  last_ = e->position();
  viewChanged();
}

void ZoomChartView::mouseReleaseEvent(QMouseEvent* e) {
  if (panning_) {
    panning_ = false;
    return;
  }
  if (interactive_ && e->button() == Qt::RightButton) {
    resetZoom(chart());
    viewChanged();
    return;
  }
  QChartView::mouseReleaseEvent(e);  // the rubber band's zoom
  if (!interactive_) return;
  niceTicks();
  viewChanged();
}

// A zoom keeps the axes' tick intervals: zoomed far in, a time axis showed one label or none.
void ZoomChartView::niceTicks() {
  for (QValueAxis* v : dynamicValueAxes(chart())) setNiceTicks(v);
}

}  // namespace implab::ui
