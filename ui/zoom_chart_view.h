// A chart view that zooms and pans only while the run is paused (while running, the plots' time
// window follows the data): drag a rectangle or turn the wheel to zoom, Shift+drag or the middle
// button to pan, right-click to reset. Used by every live plot (plot_panel.h, energy_plot.h).
#pragma once

#include <QtCharts/QChartView>
#include <functional>

namespace implab::ui {

class ZoomChartView : public QChartView {
 public:
  explicit ZoomChartView(QChart* c, QWidget* parent);
  void setInteractive(bool on);
  bool interactive() const { return interactive_; }
  // Called after the user zoomed, panned or reset the view, with the axes at their new ranges:
  // the owner redraws the curves over them from its full data (a zoom alone only magnifies the
  // points drawn for the whole view).
  void setOnViewChanged(std::function<void()> f) { on_view_changed_ = std::move(f); }

 protected:
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;

 private:
  void niceTicks();
  void viewChanged();
  std::function<void()> on_view_changed_;
  bool interactive_ = false;
  bool panning_ = false;
  QPointF last_;
};

}  // namespace implab::ui
