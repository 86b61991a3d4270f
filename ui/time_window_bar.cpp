#include "time_window_bar.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <algorithm>

namespace implab::ui {

namespace {
// A one-line hint that ends in "…" where the pane is too narrow for it, instead of being cut off
// mid-word at the pane's edge ("Shift+drag: pa"); the bar's tooltip says it in full.
class ElidedLabel : public QLabel {
 public:
  using QLabel::QLabel;
  void setFullText(const QString& text) {
    full_ = text;
    elide();
  }

 protected:
  void resizeEvent(QResizeEvent* e) override {
    QLabel::resizeEvent(e);
    elide();
  }

 private:
  void elide() { setText(fontMetrics().elidedText(full_, Qt::ElideRight, std::max(0, width()))); }
  QString full_;
};
}  // namespace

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
  note_ = new QLabel(this);
  note_->setStyleSheet("color: #566573; font-style: italic;");
  note_->hide();
  bar->addWidget(note_);
  // Beside the controls, how to zoom (while paused) or that pausing allows it; under them, the
  // timeline cursor's read-out when scrubbed. Neither line ever widens the tab, and the read-out's
  // line keeps its height when empty, so the plots keep their size as the cursor comes and goes.
  info_ = new ElidedLabel(this);
  info_->setEnabled(false);  // a hint: the palette's grey
  info_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  info_->setToolTip(
      tr("While paused: drag to zoom, Shift+drag to pan, the wheel zooms, a "
         "right-click resets the view"));
  bar->addWidget(info_, 1);
  cursor_label_ = new QLabel(this);
  cursor_label_->setStyleSheet("color: #b9770e;");
  cursor_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  // Two lines, wrapped between the figures: one line cut the read-out off at the pane's edge.
  // Fixed, so that a scrub never moves the plots.
  cursor_label_->setWordWrap(true);
  cursor_label_->setFixedHeight(2 * cursor_label_->fontMetrics().lineSpacing() + 2);
  root->addWidget(cursor_label_);
  setPaused(false);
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

void TimeWindowBar::setPaused(bool paused) {
  static_cast<ElidedLabel*>(info_)->setFullText(
      paused ? tr("drag: zoom · Shift+drag: pan · wheel · right-click: reset")
             : tr("pause to zoom and pan"));
}

void TimeWindowBar::showCursor(const QString& text) {
  cursor_label_->setText(text);
  cursor_label_->setToolTip(text);  // the whole read-out, where the line is too narrow
}

QString TimeWindowBar::cursorText() const { return cursor_label_->text(); }

void TimeWindowBar::setNote(const QString& text) {
  legend_note_ = text;
  showNote();
}

void TimeWindowBar::showZoomResolution(int chart, double period_s) {
  if (chart < 0) {
    zoom_periods_.clear();
  } else {
    if (size_t(chart) >= zoom_periods_.size()) zoom_periods_.resize(size_t(chart) + 1, 0.0);
    zoom_periods_[size_t(chart)] = std::max(0.0, period_s);
  }
  const double coarsest =
      zoom_periods_.empty() ? 0.0 : *std::max_element(zoom_periods_.begin(), zoom_periods_.end());
  const QString note = coarsest > 0.0
                           ? tr("zoomed past the whole run's resolution: a point every %1 ms")
                                 .arg(coarsest * 1e3, 0, 'g', 3)
                           : QString();
  if (note == zoom_note_) return;  // every frame
  zoom_note_ = note;
  showNote();
}

void TimeWindowBar::showNote() {
  QStringList parts;
  for (const QString& p : {legend_note_, zoom_note_})
    if (!p.isEmpty()) parts << p;
  const QString text = parts.join(QStringLiteral(" · "));
  note_->setText(text);
  note_->setVisible(!text.isEmpty());
}

QString TimeWindowBar::note() const { return note_->text(); }

}  // namespace implab::ui
