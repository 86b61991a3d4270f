#include "timeline_bar.h"

#include <QHBoxLayout>
#include <QHelpEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QToolButton>
#include <QToolTip>
#include <algorithm>
#include <cmath>

#include "implab/event.h"
#include "implab/live_ramp.h"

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
  std::vector<Mark> marks;
  for (long k : steps) marks.push_back({k, k, {}});
  setMarks(std::move(marks));
}

void TimelineBar::setMarks(std::vector<Mark> marks) {
  marks_ = std::move(marks);
  update();
}

std::vector<TimelineBar::Mark> TimelineBar::marksOf(const Timeline& tl) {
  std::vector<Mark> out;
  Scenario sc = tl.initial;  // the targets
  // The ramps replayed as the Simulator runs them, for the values in force at each event: a
  // change made while an earlier one still travels ramps from where the value has got to, not
  // from the earlier target.
  LiveRamps ramps;
  for (const Event& e : tl.events) {
    Mark m{e.step, e.step, {}};
    switch (e.kind) {
      case Event::Kind::kSet: {
        Scenario next = sc;
        try {
          next = applySet(sc, e);
        } catch (const ScenarioError&) {  // refused: changes nothing, so no band
        }
        Scenario in_force = sc;
        ramps.apply(e.step, &in_force);
        // Only the keys this event changes: another ramp still under way is not its band.
        const double ramp = LiveRamps::duration(in_force, sc, next);
        ramps.retarget(in_force, next, e.step);
        m.end_k = e.step + std::lround(ramp / tl.step);
        m.text = QString::fromStdString(LiveRamps::describe(sc, next));
        sc = next;
        break;
      }
      case Event::Kind::kPerturbation:
        m.text = e.on ? tr("perturbation at (%1, %2) m").arg(e.anchor(0)).arg(e.anchor(1))
                      : tr("perturbation released");
        break;
      case Event::Kind::kReset:
        m.text = tr("reset");
        ramps.clear();  // the start pose with the values set: every ramp has arrived
        break;
    }
    out.push_back(std::move(m));
  }
  return out;
}

void TimelineBar::setPreviousBranch(bool shown) { clear_branch_->setVisible(shown); }

QRectF TimelineBar::groove() const {
  // Up to the time label, where the layout put it (kTextWidth at least): with the "Clear previous
  // branch" button the two need more, and the orange "past: t = …" was drawn over the groove.
  const double right = std::min<double>(width() - kTextWidth, label_->geometry().left() - 8.0);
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
  // Events as ticks: where the experiment was changed live; a ramp (slew, filter) as a band from
  // the tick to where the value has arrived.
  for (const Mark& m : marks_) {
    if (m.k < start_k_ || m.k > latest_k_) continue;
    if (m.end_k > m.k) {
      const double x1 = xOf(std::min(m.end_k, latest_k_));
      p.setPen(Qt::NoPen);
      p.setBrush(QColor(211, 84, 0, 90));
      p.drawRect(
          QRectF(QPointF(xOf(m.k), g.top() - 5), QPointF(std::max(x1, xOf(m.k) + 2), g.top())));
    }
    p.setPen(QPen(QColor("#d35400"), 1.5));
    p.drawLine(QPointF(xOf(m.k), g.top() - 5), QPointF(xOf(m.k), g.top()));
  }
  // The handle; amber while in the past.
  p.setPen(QPen(pal.color(QPalette::WindowText), 1.2));
  p.setBrush(position_k_ < latest_k_ ? QColor("#f5b041") : pal.color(QPalette::Button));
  p.drawEllipse(QPointF(x, g.center().y()), 7, 7);
}

bool TimelineBar::event(QEvent* e) {
  if (e->type() != QEvent::ToolTip) return QWidget::event(e);
  const auto* help = static_cast<QHelpEvent*>(e);
  const double x = help->pos().x();
  // The nearest mark within a few pixels, or inside its ramp's band.
  const Mark* best = nullptr;
  double best_d = 6.0;
  for (const Mark& m : marks_) {
    if (m.k < start_k_ || m.k > latest_k_ || m.text.isEmpty()) continue;
    const double x0 = xOf(m.k), x1 = xOf(std::min(m.end_k, latest_k_));
    const double d = x < x0 ? x0 - x : (x > x1 ? x - x1 : 0.0);
    if (d < best_d) best_d = d, best = &m;
  }
  if (!best) return QWidget::event(e);  // the bar's own tooltip
  QString text = tr("t = %1 s: %2").arg((best->k - start_k_) * h_, 0, 'f', 4).arg(best->text);
  if (best->end_k > best->k)
    text += tr("; arrives by t = %1 s").arg((best->end_k - start_k_) * h_, 0, 'f', 4);
  QToolTip::showText(help->globalPos(), text, this);
  return true;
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
