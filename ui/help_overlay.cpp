#include "help_overlay.h"

#include <QPainter>
#include <algorithm>

namespace implab::ui {

namespace {
const char* const kLines[][2] = {
    {"Space", "run / pause"},
    {"Left / Right", "one step back / forward (while paused)"},
    {"Shift+Left / Right", "one frame (20 ms) back / forward (while paused)"},
    {"Home / End", "the start / the latest step of the timeline"},
    {"Backspace", "reset to t = 0 (recorded: a replay resets there too)"},
    {"-  /  =", "slower / faster (0.1x to 10x real time)"},
    {"Ctrl+O / Ctrl+S", "open / save a scenario (JSON)"},
    {"Ctrl+E", "export plots (PNG, SVG) and data (CSV + JSON)"},
    {"Ctrl+Shift+E", "export a video of the run (MP4, WebM, GIF)"},
    {"Ctrl+P", "screenshot of the window (PNG)"},
    {"K", "keep this run, to compare with (the Runs table)"},
    {"Ctrl+Z / Ctrl+Shift+Z", "undo / redo a change (Ctrl+Y redoes too; Ctrl+H: history)"},
    {"Ctrl+J", "the XY path / the plots"},
    {"Ctrl+M", "the sweep map / the plots"},
    {"Ctrl+G", "the energy plot (balance, stored, dissipated; passivity flag)"},
    {"Ctrl+I", "measure the achieved impedance (Bode plot and fit)"},
    {"F1", "this help"},
    {"", ""},
    {"drag the wall", "move it along its normal"},
    {"drag the round handle", "turn the wall"},
    {"double-click the wall", "remove / restore it"},
    {"Ctrl+drag", "pull the end effector with a spring (the filter feels it)"},
    {"wheel / drag background", "zoom / pan the scene (Ctrl+0 fits it again)"},
    {"plots, while paused", "drag a box to zoom, Shift+drag to pan, wheel, right-click resets"},
    {"drag the timeline bar", "scrub (pauses); resume or change anything: a new branch"},
};
}  // namespace

HelpOverlay::HelpOverlay(QWidget* parent) : QWidget(parent) {
  hide();
  setFocusPolicy(Qt::StrongFocus);
}

void HelpOverlay::toggle() {
  if (isVisible()) {
    hide();
    return;
  }
  setGeometry(parentWidget()->rect());
  raise();
  show();
  setFocus();
}

void HelpOverlay::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(20, 24, 28, 200));
  const int n = int(std::size(kLines));
  // 26 px a line, closer in a window too short for that.
  const double line = std::clamp((height() - 90.0) / n, 18.0, 26.0);
  const QRectF card(width() / 2.0 - 330, height() / 2.0 - 35 - n * line / 2, 660, n * line + 70);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor("#fbfbf8"));
  p.drawRoundedRect(card, 10, 10);
  QFont f = font();
  f.setPointSizeF(f.pointSizeF() * 1.25);
  f.setBold(true);
  p.setFont(f);
  p.setPen(QColor("#2d3436"));
  p.drawText(card.adjusted(24, 14, 0, 0), Qt::AlignLeft | Qt::AlignTop, tr("Keys and mouse"));
  f.setPointSizeF(f.pointSizeF() / 1.25);
  for (int i = 0; i < n; ++i) {
    const double y = card.top() + 56 + i * line;
    f.setBold(true);
    p.setFont(f);
    p.drawText(QPointF(card.left() + 24, y), QString::fromUtf8(kLines[i][0]));
    f.setBold(false);
    p.setFont(f);
    p.drawText(QPointF(card.left() + 250, y), QString::fromUtf8(kLines[i][1]));
  }
}

}  // namespace implab::ui
