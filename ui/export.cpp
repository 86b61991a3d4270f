#include "export.h"

#include <QBuffer>
#include <QFileInfo>
#include <QImage>
#include <QPainter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <stdexcept>

#include "implab/run_log.h"

namespace implab::ui {

namespace {
void commit(QSaveFile& f, const QByteArray& bytes) {
  if (f.write(bytes) != bytes.size() || !f.commit())
    throw std::runtime_error("cannot write '" + f.fileName().toStdString() +
                             "': " + f.errorString().toStdString());
}

void open(QSaveFile& f) {
  if (!f.open(QIODevice::WriteOnly))
    throw std::runtime_error("cannot write '" + f.fileName().toStdString() +
                             "': " + f.errorString().toStdString());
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
  QSaveFile f(path);
  open(f);
  commit(f, bytes);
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
  QSaveFile f(path);
  open(f);
  commit(f, bytes);
}

void saveFigure(const QString& path, QSize size, const QString& title, const PaintFn& paint) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix == "png") return savePng(path, size, paint);
  if (suffix == "svg") return saveSvg(path, size, title, paint);
  throw std::runtime_error("'" + path.toStdString() +
                           "': the figure's file must end in .png or .svg");
}

void saveRunData(const QString& csv_path, const Scenario& sc, const std::vector<Snapshot>& rows,
                 double sample) {
  std::string csv(csvHeader());
  // The metrics of the recorded rows, one every `sample` seconds: each row stands for that long.
  Scenario at_rows = sc;
  at_rows.sim.step = sample;
  MetricsAccumulator acc(at_rows);
  for (const Snapshot& row : rows) {
    appendCsvRow(&csv, row);
    acc.add(metricSample(row));
  }
  const Snapshot last = rows.empty() ? Snapshot{} : rows.back();
  const auto record = runRecord(sc, false, "", last.step, last.t, sample,
                                QFileInfo(csv_path).fileName().toStdString(), acc.finish());
  // The record first: a CSV never stands without the parameters that made it.
  QSaveFile side(QString::fromStdString(recordPathFor(csv_path.toStdString())));
  open(side);
  commit(side, QByteArray::fromStdString(record.dump(2) + "\n"));
  QSaveFile data(csv_path);
  open(data);
  commit(data, QByteArray::fromStdString(csv));
}

}  // namespace implab::ui
