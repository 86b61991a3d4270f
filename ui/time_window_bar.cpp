#include "time_window_bar.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>

namespace implab::ui {

TimeWindowBar::TimeWindowBar(double window_s, double max_s, QWidget* parent) : QWidget(parent) {
  auto* bar = new QHBoxLayout(this);
  bar->setContentsMargins(0, 0, 0, 0);
  bar->addWidget(new QLabel(tr("Window"), this));
  window_box_ = new QDoubleSpinBox(this);
  window_box_->setRange(1, max_s);
  window_box_->setValue(window_s);
  window_box_->setSuffix(" s");
  window_box_->setDecimals(0);
  bar->addWidget(window_box_);
  whole_box_ = new QCheckBox(tr("whole run"), this);
  bar->addWidget(whole_box_);
  auto* hint =
      new QLabel(tr("paused: drag to zoom, Shift+drag to pan, wheel, right-click resets"), this);
  hint->setEnabled(false);
  hint->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // never widens the tab
  bar->addWidget(hint, 1);
  connect(window_box_, &QDoubleSpinBox::valueChanged, this, &TimeWindowBar::windowEdited);
  connect(whole_box_, &QCheckBox::toggled, this, &TimeWindowBar::wholeRunToggled);
}

void TimeWindowBar::showWindow(double seconds) {
  const QSignalBlocker block(window_box_);
  window_box_->setValue(seconds);
}

void TimeWindowBar::showWholeRun(bool whole) {
  const QSignalBlocker block(whole_box_);
  whole_box_->setChecked(whole);
}

}  // namespace implab::ui
