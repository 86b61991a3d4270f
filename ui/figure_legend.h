// The legend an exported figure draws above its charts for the curves they all share (the kept
// runs, the previous branch). In the window those are named by the kept runs' strip and the
// window bar; a chart's own legend is one row that Qt lays out in equal cells, and with them in it
// every name was cut ("previous bra…", "Kt 90→4…"). Here each entry keeps its whole name and the
// rows wrap at the figure's width.
#pragma once

#include <QFont>
#include <QList>
#include <QPen>
#include <QRectF>
#include <QString>

class QPainter;

namespace implab::ui {

struct LegendEntry {
  QString name;
  QPen pen;  // the curve's stroke: colour, width, dashes
};

class FigureLegend {
 public:
  FigureLegend(QList<LegendEntry> entries, QFont font, QColor text);

  bool isEmpty() const { return entries_.isEmpty(); }
  const QList<LegendEntry>& entries() const { return entries_; }
  // Each entry's rectangle (swatch and name) laid out in rows within `width`, from (0, 0); an
  // entry is elided only when its name alone is wider than a row.
  QList<QRectF> layout(double width) const;
  double height(double width) const;  // the rows' height within `width`; 0 when empty
  // Draws the entries in r (r.height() >= height(r.width())).
  void paint(QPainter* p, const QRectF& r) const;

 private:
  double rowHeight() const;
  double naturalWidth(const LegendEntry& e) const;  // swatch, gap and the whole name

  QList<LegendEntry> entries_;
  QFont font_;
  QColor text_;
};

}  // namespace implab::ui
