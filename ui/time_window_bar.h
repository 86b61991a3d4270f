// The bar above the time plots (the plots and the energy plot): the window's length in seconds,
// "whole run", and the hint for zooming while paused. Both plots show the same window.
#pragma once

#include <QWidget>

class QCheckBox;
class QDoubleSpinBox;

namespace implab::ui {

class TimeWindowBar : public QWidget {
  Q_OBJECT
 public:
  TimeWindowBar(double window_s, double max_s, QWidget* parent);
  // Show a value set elsewhere, without emitting.
  void showWindow(double seconds);
  void showWholeRun(bool whole);

 signals:
  void windowEdited(double seconds);
  void wholeRunToggled(bool whole);

 private:
  QDoubleSpinBox* window_box_;
  QCheckBox* whole_box_;
};

}  // namespace implab::ui
