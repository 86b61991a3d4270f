// Exports: figures as PNG or SVG, data as the CLI's CSV with its JSON record. The bytes are made
// in memory and written by core's one output writer (implab/atomic_file.h): a regular file is
// complete or absent, a link is followed, a FIFO or a device is written in place; a failure
// throws std::runtime_error naming the file and the reason.
#pragma once

#include <QRectF>
#include <QSize>
#include <QString>
#include <QStringList>
#include <functional>
#include <vector>

#include "implab/event.h"
#include "implab/scenario.h"
#include "implab/simulator.h"

class QPainter;

namespace implab::ui {

using PaintFn = std::function<void(QPainter* painter, const QRectF& target)>;

// By the file's ending: .png (size in pixels) or .svg (size in points).
void saveFigure(const QString& path, QSize size, const QString& title, const PaintFn& paint);
void savePng(const QString& path, QSize size, const PaintFn& paint);
void saveSvg(const QString& path, QSize size, const QString& title, const PaintFn& paint);

// rows → path (CSV, the CLI's columns) and, when that is a regular file, its record beside it
// (path with .json): sc is the scenario at t = 0 and events the live changes, so that the record
// replays the rows; its metrics and step count are that replay's (run.h), as the CLI's. Returns
// the files written.
QStringList saveRunData(const QString& csv_path, const Scenario& sc,
                        const std::vector<Snapshot>& rows, double sample,
                        const std::vector<Event>& events = {});

}  // namespace implab::ui
