#include "export.h"

#include <QBuffer>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QMessageBox>
#include <QPainter>
#include <QSvgGenerator>
#include <stdexcept>

#include "implab/atomic_file.h"
#include "implab/run.h"
#include "implab/run_log.h"

namespace implab::ui {

namespace {
std::string localPath(const QString& path) { return QFile::encodeName(path).toStdString(); }

void writeBytes(const QString& path, const QByteArray& bytes) {
  writeFileAtomically(localPath(path),
                      std::string_view(bytes.constData(), static_cast<size_t>(bytes.size())));
}
}  // namespace

QStringList ExportFiles::all() const {
  QStringList out;
  for (const QString& f : {plots_png, plots_svg})
    if (!f.isEmpty()) out << f;
  for (const Figure& f : each) out << f.png << f.svg;
  for (const QString& f : {runs_csv, csv, record})
    if (!f.isEmpty()) out << f;
  return out;
}

ExportFiles exportFiles(const ExportRequest& req, bool with_kept_runs) {
  if (req.name.isEmpty()) throw std::runtime_error("the run name is empty");
  const QString base = req.folder + "/" + req.name;
  ExportFiles f;
  if (req.plots_png) f.plots_png = base + "-plots.png";
  if (req.plots_svg) f.plots_svg = base + "-plots.svg";
  if (req.each_plot)
    for (const char* n : {"x", "y", "force", "xy"})
      f.each.push_back({base + "-" + n + ".png", base + "-" + n + ".svg"});
  if (with_kept_runs) f.runs_csv = base + "-runs.csv";
  if (req.data) {
    f.csv = base + ".csv";
    // saveRunData's rule (recordPathBeside): a record beside a regular file only. For a path the
    // writer refuses there is none; the writing then fails on the CSV with the writer's reason.
    f.record = QFile::decodeName(QByteArray::fromStdString(recordPathBeside(localPath(f.csv))));
  }
  return f;
}

QStringList existingFiles(const QStringList& planned) {
  QStringList out;
  for (const QString& p : planned) {
    const QFileInfo fi(p);  // follows links: a link to a file is that file
    if (fi.exists() && fi.isFile()) out << p;
  }
  return out;
}

bool confirmExport(QWidget* parent, const QStringList& planned, const QString& keep,
                   QString* status) {
  if (!keep.isEmpty()) {
    for (const QString& p : planned) {
      if (!sameFile(localPath(p), localPath(keep))) continue;
      const QString why =
          QObject::tr(
              "'%1' is the scenario file '%2': exporting would replace it. Give the run "
              "another name or folder.")
              .arg(p, keep);
      QMessageBox::warning(parent, QObject::tr("Export refused"), why);
      if (status) *status = QObject::tr("Nothing exported: %1").arg(why);
      return false;
    }
  }
  const QStringList existing = existingFiles(planned);
  if (existing.isEmpty()) return true;
  QStringList names;
  QStringList folders;
  for (const QString& p : existing) {
    const QFileInfo fi(p);
    names << fi.fileName();
    if (!folders.contains(fi.path())) folders << fi.path();
  }
  const QString where = folders.size() == 1 ? QObject::tr(" in %1").arg(folders.front()) : "";
  const QString text =
      existing.size() == 1
          ? QObject::tr("Replace the existing file %1%2?").arg(names.front(), where)
          : QObject::tr("Replace %1 existing files%2? %3")
                .arg(existing.size())
                .arg(where, names.join(", "));
  const auto answer = QMessageBox::question(parent, QObject::tr("Replace files?"), text,
                                            QMessageBox::Yes | QMessageBox::No, QMessageBox::No);
  if (answer == QMessageBox::Yes) return true;
  if (status)
    *status = QObject::tr("Nothing exported: kept %1%2 (%3)")
                  .arg(existing.size() == 1 ? QObject::tr("the existing file")
                                            : QObject::tr("%1 existing files").arg(existing.size()),
                       where, names.join(", "));
  return false;
}

void savePng(const QString& path, QSize size, const PaintFn& paint) {
  QImage img(size, QImage::Format_ARGB32_Premultiplied);
  img.fill(Qt::white);
  {
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    paint(&p, QRectF(QPointF(0, 0), QSizeF(size)));
  }
  QByteArray bytes;
  QBuffer buf(&bytes);
  buf.open(QIODevice::WriteOnly);
  if (!img.save(&buf, "PNG"))
    throw std::runtime_error("cannot encode PNG for '" + path.toStdString() + "'");
  writeBytes(path, bytes);
}

void saveSvg(const QString& path, QSize size, const QString& title, const PaintFn& paint) {
  QByteArray bytes;
  QBuffer buf(&bytes);
  buf.open(QIODevice::WriteOnly);
  {
    QSvgGenerator gen;
    gen.setOutputDevice(&buf);
    gen.setSize(size);
    gen.setViewBox(QRect(QPoint(0, 0), size));
    gen.setTitle(title);
    gen.setDescription(QStringLiteral("Impedance Lab"));
    QPainter p(&gen);
    paint(&p, QRectF(QPointF(0, 0), QSizeF(size)));
  }
  writeBytes(path, bytes);
}

void saveFigure(const QString& path, QSize size, const QString& title, const PaintFn& paint) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix == "png") return savePng(path, size, paint);
  if (suffix == "svg") return saveSvg(path, size, title, paint);
  throw std::runtime_error("'" + path.toStdString() +
                           "': the figure's file must end in .png or .svg");
}

QStringList saveRunData(const QString& csv_path, const Scenario& sc,
                        const std::vector<Snapshot>& rows, double sample,
                        const std::vector<Event>& events) {
  std::string csv(csvHeader());
  for (const Snapshot& row : rows) appendCsvRow(&csv, row);
  // The record's figures are the replay's, which the rows are: the metrics at every step with the
  // values in force (not from the rows, one per `sample`, with the values of t = 0), the steps
  // across resets. So the record says what `impedance-lab-cli run` of it says, number for number.
  Simulator replay(sc);
  RunOptions opts;
  opts.sample = sample;
  opts.events = &events;
  const RunResult r = runToEnd(replay, opts);
  auto record = runRecord(sc, r.diverged, r.message, r.steps, r.resets, r.t_end, sample,
                          QFileInfo(csv_path).fileName().toStdString(), r.metrics);
  record["events"] = eventsToJson(events);  // with sc at t = 0: the record replays the rows
  AtomicFile data(localPath(csv_path));
  data.write(csv);
  QStringList written{csv_path};
  // A record beside a regular file only, never beside a FIFO or a device.
  if (const std::string side = recordPathBeside(localPath(csv_path)); !side.empty()) {
    // The record first: a CSV never stands without the parameters that made it.
    writeFileAtomically(side, record.dump(2) + "\n");
    written << QFile::decodeName(QByteArray::fromStdString(side));
  }
  data.commit();
  return written;
}

}  // namespace implab::ui
