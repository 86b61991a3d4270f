#include "figure_legend.h"

#include <QFontMetricsF>
#include <QPainter>
#include <algorithm>
#include <utility>

namespace implab::ui {
namespace {
constexpr double kSwatch = 22.0;   // the line drawn before a name [px at the figure's scale 1]
constexpr double kGap = 6.0;       // between the swatch and the name
constexpr double kSpacing = 18.0;  // between entries of a row
constexpr double kMargin = 4.0;    // above the first row and below the last
}  // namespace

FigureLegend::FigureLegend(QList<LegendEntry> entries, QFont font, QColor text)
    : entries_(std::move(entries)), font_(std::move(font)), text_(std::move(text)) {}

double FigureLegend::rowHeight() const { return QFontMetricsF(font_).height() * 1.35; }

double FigureLegend::naturalWidth(const LegendEntry& e) const {
  return kSwatch + kGap + QFontMetricsF(font_).horizontalAdvance(e.name);
}

QList<QRectF> FigureLegend::layout(double width) const {
  QList<QRectF> out;
  const double row_h = rowHeight();
  double x = 0.0, y = kMargin;
  for (const LegendEntry& e : entries_) {
    const double w = std::min(naturalWidth(e), width);
    if (x > 0.0 && x + w > width) {  // the next row
      x = 0.0;
      y += row_h;
    }
    out.append(QRectF(x, y, w, row_h));
    x += w + kSpacing;
  }
  return out;
}

double FigureLegend::height(double width) const {
  if (entries_.isEmpty()) return 0.0;
  return layout(width).back().bottom() + kMargin;
}

void FigureLegend::paint(QPainter* p, const QRectF& r) const {
  if (entries_.isEmpty()) return;
  const QList<QRectF> rects = layout(r.width());
  // The rows centred in the width, like the charts' own legends.
  QList<double> shift(rects.size(), 0.0);
  for (int i = 0; i < rects.size();) {
    int j = i;
    while (j + 1 < rects.size() && rects[j + 1].top() == rects[i].top()) ++j;
    const double s = (r.width() - rects[j].right()) / 2.0;
    for (int k = i; k <= j; ++k) shift[k] = s;
    i = j + 1;
  }
  p->save();
  p->setFont(font_);
  const QFontMetricsF fm(font_);
  for (int i = 0; i < rects.size(); ++i) {
    const QRectF e = rects[i].translated(r.topLeft() + QPointF(shift[i], 0.0));
    const double mid = e.center().y();
    QPen pen = entries_[i].pen;
    pen.setCapStyle(Qt::FlatCap);
    p->setPen(pen);
    p->drawLine(QPointF(e.left(), mid), QPointF(e.left() + kSwatch, mid));
    p->setPen(text_);
    const QRectF text(e.left() + kSwatch + kGap, e.top(), e.width() - kSwatch - kGap, e.height());
    p->drawText(text, Qt::AlignLeft | Qt::AlignVCenter,
                fm.elidedText(entries_[i].name, Qt::ElideRight, text.width() + 0.5));
  }
  p->restore();
}

}  // namespace implab::ui
