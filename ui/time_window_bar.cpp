#include "time_window_bar.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QVBoxLayout>

namespace implab::ui {

TimeWindowBar::TimeWindowBar(double window_s, double max_s, QWidget* parent) : QWidget(parent) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(0, 0, 0, 0);
  root->setSpacing(2);
  auto* bar = new QHBoxLayout;
  root->addLayout(bar);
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
  cursor_label_ = new QLabel(this);
  cursor_label_->setStyleSheet("color: #b9770e;");
  cursor_label_->hide();
  root->addWidget(cursor_label_);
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

void TimeWindowBar::showCursor(const QString& text) {
  cursor_label_->setText(text);
  cursor_label_->setVisible(!text.isEmpty());
}

QString TimeWindowBar::cursorText() const {
  return cursor_label_->isHidden() ? QString() : cursor_label_->text();
}

}  // namespace implab::ui
