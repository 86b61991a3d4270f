// The bar above the time plots (the plots and the energy plot): the window's length in seconds,
// "whole run", the hint for zooming while paused, and under it the timeline cursor's read-out.
// Both plots show the same window.
#pragma once

#include <QWidget>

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
  // The values at the timeline's cursor, in a line under the bar; empty hides it.
  void showCursor(const QString& text);
  QString cursorText() const;  // empty when hidden

 signals:
  void windowEdited(double seconds);
  void wholeRunToggled(bool whole);

 private:
  QDoubleSpinBox* window_box_;
  QCheckBox* whole_box_;
  QLabel* cursor_label_;
};

}  // namespace implab::ui
