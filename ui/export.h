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
class QWidget;

namespace implab::ui {

// File > Export plots and data: files are <folder>/<name>.csv, <name>.json, <name>-plots.png, ...
struct ExportRequest {
  QString folder, name;
  int png_width = 1600;  // [px]; the height follows the plots' aspect
  bool plots_png = true, plots_svg = true, each_plot = false, data = true;
};

// The files an export of req writes, by what each holds (empty: not written): the one place their
// names are made, for the writer and for the question asked before it replaces any.
struct ExportFiles {
  struct Figure {
    QString png, svg;
  };
  QString plots_png, plots_svg;  // all plots as one figure
  std::vector<Figure> each;      // each plot: x, y, force, then the XY path
  QString runs_csv;              // the kept runs' table
  QString csv, record;           // the run's rows and, beside a regular file only, its record
  QStringList all() const;       // in the order they are written
};
ExportFiles exportFiles(const ExportRequest& req, bool with_kept_runs);

// Before an export writes `planned`, nothing written yet. Returns true to go ahead. Refuses (a
// warning naming the file) when one of them is `keep` however spelt (sameFile: the scenario file
// the program opened or saved, which the record beside the CSV would replace); else, when some of
// them exist, asks once, default No: "Replace 5 existing files in FOLDER? run.csv, run.json, ...".
// On false, *status says what happened, for the status bar.
bool confirmExport(QWidget* parent, const QStringList& planned, const QString& keep,
                   QString* status);
// The planned files that exist already as regular files (through links): what writing replaces.
// A FIFO or a device is written in place, not replaced.
QStringList existingFiles(const QStringList& planned);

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
