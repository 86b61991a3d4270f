// The timeline bar, below the scene and the plots: the run since the last reset, from its start
// to the latest step simulated, the position (a handle), the events as ticks, and the time.
// Dragging scrubs: it reports the step under the mouse (scrubbed); the main window hands it to
// the runner (SimRunner::seek), which pauses and restores that step. While the position is in the
// past it says so: resuming, or changing anything, continues from there as a new branch.
// A change made under the slew or filter live policy (live_policy.h) is drawn with its ramp: a
// band from the event to where the value has arrived (slew: |Δ| / rate; filter: 5 τ), and the
// tooltip over a mark says what changed and how ("Dt 2 → 200 (filter τ = 0.2 s)").
#pragma once

#include <QString>
#include <QWidget>
#include <vector>

#include "implab/sim_runner.h"

class QLabel;
class QToolButton;

namespace implab::ui {

class TimelineBar : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineBar(QWidget* parent = nullptr);

  // Steps are the experiment's indices k; h [s] converts them to the time since the last reset.
  void setRange(long start_k, long latest_k, long position_k, double h);
  struct Mark {
    long k = 0;      // the event's step
    long end_k = 0;  // where its ramp has arrived (k when instant)
    QString text;    // what changed
  };
  void setEvents(std::vector<long> steps);  // where live changes happened
  void setMarks(std::vector<Mark> marks);   // the same, with their ramps and descriptions
  // The marks of a recorded experiment: each event against the scenario it changed.
  static std::vector<Mark> marksOf(const Timeline& tl);
  const std::vector<Mark>& marks() const { return marks_; }
  void setPreviousBranch(bool shown);  // a dashed previous branch is in the plots
  long stepAt(double x) const;         // the step under a widget x coordinate
  double xOf(long k) const;            // the widget x coordinate of step k
  long position() const { return position_k_; }

  QSize sizeHint() const override { return {800, 40}; }

 signals:
  void scrubbed(long k);
  void clearBranchRequested();

 protected:
  bool event(QEvent* e) override;  // the marks' tooltips
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;

 private:
  QRectF groove() const;

  long start_k_ = 0, latest_k_ = 0, position_k_ = 0;
  double h_ = 1e-4;
  std::vector<Mark> marks_;
  bool dragging_ = false;
  QLabel* label_ = nullptr;
  QToolButton* clear_branch_ = nullptr;
};

}  // namespace implab::ui
