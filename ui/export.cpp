#include "export.h"

#include <QBuffer>
#include <QFile>
#include <QFileInfo>
#include <QImage>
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
  if (data.isFile()) {  // a record beside a regular file only, never beside a FIFO or a device
    // The record first: a CSV never stands without the parameters that made it.
    const std::string side = recordPathFor(localPath(csv_path));
    writeFileAtomically(side, record.dump(2) + "\n");
    written << QFile::decodeName(QByteArray::fromStdString(side));
  }
  data.commit();
  return written;
}

}  // namespace implab::ui
