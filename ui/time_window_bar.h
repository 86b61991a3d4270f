// The bar above the time plots (the plots and the energy plot): the window's length in seconds,
// "whole run", how to zoom (paused) or that pausing allows it, and under them the timeline
// cursor's read-out when scrubbed. Both plots show the same window.
#pragma once

#include <QWidget>
#include <vector>

class QCheckBox;
class QDoubleSpinBox;
class QLabel;

namespace implab::ui {

class TimeWindowBar : public QWidget {
  Q_OBJECT
 public:
  TimeWindowBar(double window_s, double max_s, QWidget* parent);
  // Show a value set elsewhere, without emitting.
  void showWindow(double seconds);
  void showWholeRun(bool whole);
  void setPaused(bool paused);  // the hint follows
  // The values at the timeline's cursor, in the line under the bar; empty when not scrubbed.
  void showCursor(const QString& text);
  QString cursorText() const;  // empty when none
  // A legend note beside the controls, for what the charts' one-row legends have no room for
  // ("dashed: the previous branch"); empty: none.
  void setNote(const QString& text);
  // Chart `chart` zoomed finer than the rows it draws from (a point every period_s seconds), or
  // not (period_s <= 0); the note then names the coarsest of the bar's charts. chart < 0: none
  // is zoomed any more (running).
  void showZoomResolution(int chart, double period_s);
  QString note() const;  // the note and the zoom's resolution, as shown

 signals:
  void windowEdited(double seconds);
  void wholeRunToggled(bool whole);

 private:
  QDoubleSpinBox* window_box_;
  QCheckBox* whole_box_;
  QLabel* info_;
  QLabel* note_;
  QString legend_note_, zoom_note_;
  std::vector<double> zoom_periods_;  // per chart [s]
  void showNote();
  QLabel* cursor_label_;
};

}  // namespace implab::ui
