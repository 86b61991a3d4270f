// The look of every chart (live plots, exported figures): one place for fonts, colours, pens.
#pragma once

#include <QColor>
#include <QList>
#include <QString>
#include <Qt>
#include <functional>

class QChart;
class QLineSeries;
class QValueAxis;

namespace implab::ui {

QChart* makeChart(const QString& title);
QValueAxis* makeAxis(const QString& title);
QLineSeries* makeSeries(const QString& name, QColor colour, Qt::PenStyle style = Qt::SolidLine,
                        double width = 1.8);
void applyChartTheme(QChart* chart, bool dark);
// A round step for ticks and grids: 1, 2 or 5 × 10^k, the smallest at or above raw (raw > 0).
double niceStep(double raw);
// The axis over [lo, hi] with ticks at round values (1, 2, 5 × 10^k) anchored at 0, about five;
// nothing happens for a range that is empty or not finite.
void setNiceRange(QValueAxis* axis, double lo, double hi);
// The same ticks for the range the axis has now (after a zoom, which keeps the old interval).
void setNiceTicks(QValueAxis* axis);
// The chart's value axes with dynamic ticks (the ones setNiceRange and setNiceTicks manage).
QList<QValueAxis*> dynamicValueAxes(QChart* chart);
// Zooms the chart's view back out (QChart::zoomReset) safely: Qt restores the range from before
// the zoom but keeps the tick interval of now, and a fine interval over a wide restored range made
// Qt build one item per tick (a frozen window). The dynamic axes are coarsened first, then given
// nice ticks for the restored range.
void resetZoom(QChart* chart);
// A zoomed (or panned) chart's curves drawn again over its zoomed time: draw(t0, t1) fills them
// and may set the axes to the data's ranges, as a refresh does; the axes are then put back to the
// user's view, with nice ticks.
void redrawKeepingView(QChart* chart, const std::function<void(double t0, double t1)>& draw);
// A chart's value axis (every chart here has one per orientation).
QValueAxis* axisOf(QChart* chart, Qt::Orientation o);
// The axis grown to show [lo, hi] whole, with a 5% margin, when it does not already (a previous
// branch, a kept run or a reference drawn over the live curves).
void widenToShow(QValueAxis* axis, double lo, double hi);

// Keeps the plot areas of charts stacked in one column on the same left and right edges, so that
// their time axes line up whatever the widths of their y labels ("0.35", "-0.05", "150"): each
// chart's left margin takes up what its labels are narrower than the widest. Follows every later
// change of labels or size. The charts must be equally wide (a column of views).
void alignPlotAreas(const QList<QChart*>& charts);

// Series colours, shared with the arm view's markers.
namespace colours {
inline const QColor kActual{"#2c3e50"}, kDesired{"#2471a3"}, kModified{"#d35400"},
    kForceX{"#c0392b"}, kForceY{"#16a085"}, kPredicted{"#17202a"}, kGhost{"#e59866"};
}

}  // namespace implab::ui
