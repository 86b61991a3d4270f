// The timeline bar, below the scene and the plots: the run since the last reset, from its start
// to the latest step simulated, the position (a handle), the events as ticks, and the time.
// Dragging scrubs: it reports the step under the mouse (scrubbed); the main window hands it to
// the runner (SimRunner::seek), which pauses and restores that step. While the position is in the
// past it says so: resuming, or changing anything, continues from there as a new branch.
#pragma once

#include <QWidget>
#include <vector>

class QLabel;
class QToolButton;

namespace implab::ui {

class TimelineBar : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineBar(QWidget* parent = nullptr);

  // Steps are the experiment's indices k; h [s] converts them to the time since the last reset.
  void setRange(long start_k, long latest_k, long position_k, double h);
  void setEvents(std::vector<long> steps);  // where live changes happened
  void setPreviousBranch(bool shown);       // a dashed previous branch is in the plots
  long stepAt(double x) const;              // the step under a widget x coordinate
  double xOf(long k) const;                 // the widget x coordinate of step k
  long position() const { return position_k_; }

  QSize sizeHint() const override { return {800, 40}; }

 signals:
  void scrubbed(long k);
  void clearBranchRequested();

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;

 private:
  QRectF groove() const;

  long start_k_ = 0, latest_k_ = 0, position_k_ = 0;
  double h_ = 1e-4;
  std::vector<long> events_;
  bool dragging_ = false;
  QLabel* label_ = nullptr;
  QToolButton* clear_branch_ = nullptr;
};

}  // namespace implab::ui
