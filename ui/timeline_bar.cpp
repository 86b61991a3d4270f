#include "timeline_bar.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QToolButton>
#include <algorithm>
#include <cmath>

namespace implab::ui {

namespace {
constexpr int kMargin = 12;      // [px] either side of the groove
constexpr int kTextWidth = 330;  // [px] for the time label and the button, on the right
}  // namespace

TimelineBar::TimelineBar(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(34);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  setToolTip(
      tr("Drag to scrub (pauses). While paused: Left/Right one step, Shift+Left/Right one "
         "frame (20 ms), Home/End the start/latest. Resuming or changing anything in the "
         "past starts a new branch."));
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(0, 0, 6, 0);
  row->addStretch(1);
  label_ = new QLabel(this);
  label_->setMinimumWidth(200);
  label_->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
  row->addWidget(label_);
  clear_branch_ = new QToolButton(this);
  clear_branch_->setText(tr("Clear previous branch"));
  clear_branch_->setToolTip(tr("Forget the dashed previous branch in the plots"));
  clear_branch_->hide();
  row->addWidget(clear_branch_);
  connect(clear_branch_, &QToolButton::clicked, this, &TimelineBar::clearBranchRequested);
}

void TimelineBar::setRange(long start_k, long latest_k, long position_k, double h) {
  if (start_k == start_k_ && latest_k == latest_k_ && position_k == position_k_ && h == h_) return;
  start_k_ = start_k;
  latest_k_ = std::max(start_k, latest_k);
  position_k_ = std::clamp(position_k, start_k_, latest_k_);
  h_ = h;
  const double t = (position_k_ - start_k_) * h_, t_end = (latest_k_ - start_k_) * h_;
  QString text = tr("t = %1 s / %2 s").arg(t, 0, 'f', 4).arg(t_end, 0, 'f', 3);
  if (position_k_ < latest_k_) text = tr("past: ") + text;
  label_->setText(text);
  label_->setStyleSheet(position_k_ < latest_k_ ? "color: #b9770e; font-weight: bold;" : "");
  update();
}

void TimelineBar::setEvents(std::vector<long> steps) {
  events_ = std::move(steps);
  update();
}

void TimelineBar::setPreviousBranch(bool shown) { clear_branch_->setVisible(shown); }

QRectF TimelineBar::groove() const {
  const double right = width() - kTextWidth;
  return QRectF(kMargin, height() / 2.0 - 4, std::max(20.0, right - kMargin), 8);
}

double TimelineBar::xOf(long k) const {
  const QRectF g = groove();
  const double span = std::max(1L, latest_k_ - start_k_);
  return g.left() + g.width() * double(k - start_k_) / span;
}

long TimelineBar::stepAt(double x) const {
  const QRectF g = groove();
  const double f = std::clamp((x - g.left()) / g.width(), 0.0, 1.0);
  return start_k_ + std::lround(f * double(latest_k_ - start_k_));
}

void TimelineBar::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const QRectF g = groove();
  const QPalette& pal = palette();
  p.setPen(Qt::NoPen);
  p.setBrush(pal.color(QPalette::Mid));
  p.drawRoundedRect(g, 4, 4);
  const double x = xOf(position_k_);
  p.setBrush(QColor("#2e86c1"));
  p.drawRoundedRect(QRectF(g.left(), g.top(), x - g.left(), g.height()), 4, 4);
  // Events as ticks: where the experiment was changed live.
  p.setPen(QPen(QColor("#d35400"), 1.5));
  for (long k : events_)
    if (k >= start_k_ && k <= latest_k_)
      p.drawLine(QPointF(xOf(k), g.top() - 5), QPointF(xOf(k), g.top()));
  // The handle; amber while in the past.
  p.setPen(QPen(pal.color(QPalette::WindowText), 1.2));
  p.setBrush(position_k_ < latest_k_ ? QColor("#f5b041") : pal.color(QPalette::Button));
  p.drawEllipse(QPointF(x, g.center().y()), 7, 7);
}

void TimelineBar::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || e->position().x() > groove().right() + kMargin) return;
  dragging_ = true;
  emit scrubbed(stepAt(e->position().x()));
}

void TimelineBar::mouseMoveEvent(QMouseEvent* e) {
  if (dragging_) emit scrubbed(stepAt(e->position().x()));
}

void TimelineBar::mouseReleaseEvent(QMouseEvent* e) {
  if (dragging_ && e->button() == Qt::LeftButton) dragging_ = false;
}

}  // namespace implab::ui
