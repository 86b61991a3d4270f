#include "video_export_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressDialog>
#include <QPushButton>
#include <QSpinBox>
#include <cmath>

#include "export.h"
#include "implab/ffmpeg_encoder.h"

namespace implab::ui {

VideoExportDialog::VideoExportDialog(const Replay& replay, double t_now, QWidget* parent)
    : QDialog(parent), replay_(replay), t_now_(t_now) {
  setWindowTitle(tr("Export video"));
  auto* form = new QFormLayout(this);

  path_ = new QLineEdit(this);
  auto* browse = new QPushButton(tr("…"), this);
  auto* prow = new QHBoxLayout;
  prow->addWidget(path_, 1);
  prow->addWidget(browse);
  form->addRow(tr("File (.mp4, .webm, .gif)"), prow);

  fps_ = new QSpinBox(this);
  fps_->setRange(kMinVideoFps, kMaxVideoFps);
  fps_->setValue(50);
  fps_->setSuffix(tr(" frames/s"));
  form->addRow(tr("Frame rate"), fps_);

  width_ = new QSpinBox(this);
  width_->setRange(kMinVideoWidth, kMaxVideoWidth);
  width_->setSingleStep(2);
  width_->setValue(1280);
  width_->setSuffix(" px");
  height_ = new QSpinBox(this);
  height_->setRange(kMinVideoHeight, kMaxVideoHeight);
  height_->setSingleStep(2);
  height_->setValue(720);
  height_->setSuffix(" px");
  auto* srow = new QHBoxLayout;
  srow->addWidget(width_);
  srow->addWidget(new QLabel(QStringLiteral("×"), this));
  srow->addWidget(height_);
  srow->addStretch(1);
  form->addRow(tr("Frame size"), srow);

  layout_ = new QComboBox(this);
  layout_->addItem(tr("scene and plots"), int(VideoLayout::kScenePlots));
  layout_->addItem(tr("scene only"), int(VideoLayout::kScene));
  form->addRow(tr("Layout"), layout_);

  from_ = new QDoubleSpinBox(this);
  to_ = new QDoubleSpinBox(this);
  for (QDoubleSpinBox* b : {from_, to_}) {
    b->setDecimals(2);
    b->setRange(0.0, std::max(t_now, 0.0));
    b->setSingleStep(0.5);
    b->setSuffix(" s");
  }
  to_->setValue(t_now);
  auto* rrow = new QHBoxLayout;
  rrow->addWidget(from_);
  rrow->addWidget(new QLabel(tr("to"), this));
  rrow->addWidget(to_);
  rrow->addStretch(1);
  form->addRow(tr("Sim time range"), rrow);

  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  form->addRow(summary_);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  message_->setStyleSheet("color: #c0392b;");
  form->addRow(message_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Cancel, this);
  buttons->addButton(tr("Export"), QDialogButtonBox::AcceptRole);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &VideoExportDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &VideoExportDialog::reject);
  connect(browse, &QPushButton::clicked, this, &VideoExportDialog::browse);
  connect(path_, &QLineEdit::textChanged, this, &VideoExportDialog::updateSummary);
  for (QSpinBox* b : {fps_, width_, height_})
    connect(b, &QSpinBox::valueChanged, this, &VideoExportDialog::updateSummary);
  for (QDoubleSpinBox* b : {from_, to_})
    connect(b, &QDoubleSpinBox::valueChanged, this, &VideoExportDialog::updateSummary);
  connect(layout_, &QComboBox::currentIndexChanged, this, &VideoExportDialog::updateSummary);
  updateSummary();
}

void VideoExportDialog::setPath(const QString& path) { path_->setText(path); }
void VideoExportDialog::setFps(int fps) { fps_->setValue(fps); }
void VideoExportDialog::setFrameSize(QSize size) {
  width_->setValue(size.width());
  height_->setValue(size.height());
}
void VideoExportDialog::setVideoLayout(VideoLayout layout) {
  layout_->setCurrentIndex(layout_->findData(int(layout)));
}
void VideoExportDialog::setRange(double t0, double t1) {
  from_->setValue(t0);
  to_->setValue(t1);
}
double VideoExportDialog::rangeStart() const { return from_->value(); }
double VideoExportDialog::rangeEnd() const { return to_->value(); }

VideoSettings VideoExportDialog::settings() const {
  VideoSettings v;
  v.path = path_->text().trimmed().toStdString();
  v.fps = fps_->value();
  v.width = width_->value();
  v.height = height_->value();
  v.layout = VideoLayout(layout_->currentData().toInt());
  return v;
}

void VideoExportDialog::browse() {
  // Not asked here: Export asks, whether the name was chosen here or typed.
  const QString p = QFileDialog::getSaveFileName(
      this, tr("Export video"), path_->text(),
      tr("MP4 video, H.264 (*.mp4);;WebM video, VP9 (*.webm);;GIF animation (*.gif)"), nullptr,
      QFileDialog::DontConfirmOverwrite);
  if (!p.isEmpty()) path_->setText(p);
}

void VideoExportDialog::updateSummary() {
  VideoSettings v = settings();
  const double h = replay_.scenario.sim.step;
  try {
    v.format = videoFormatForPath(v.path);
    const FrameRange r = frameRange(rangeStart(), rangeEnd(), v.fps, h);
    validate(v, h, r.count);
    summary_->setText(tr("%1 frames of %2 × %3 px at %4 frames/s, %5. The run is replayed headless "
                         "from t = 0 s; the live run goes on.")
                          .arg(r.count)
                          .arg(v.width)
                          .arg(v.height)
                          .arg(v.fps)
                          .arg(QString::fromUtf8(videoFormatName(v.format))));
    message_->clear();
  } catch (const ScenarioError& e) {
    summary_->clear();
    message_->setText(QString::fromStdString(e.what()));
  }
}

VideoSettings VideoExportDialog::checkedSettings() const {
  VideoSettings v = settings();
  v.format = videoFormatForPath(v.path);
  const double t0 = rangeStart(), t1 = rangeEnd();
  if (!(t1 > t0)) throw ScenarioError("video", "the range is empty: 'to' must be after 'from'");
  const double h = replay_.scenario.sim.step;
  validate(v, h, frameRange(t0, t1, v.fps, h).count);
  return v;
}

bool VideoExportDialog::exportVideo() {
  cancelled_ = false;
  error_.clear();
  const double t0 = rangeStart(), t1 = rangeEnd();
  try {
    const VideoSettings v = checkedSettings();
    const std::optional<std::string> ffmpeg = findOnPath("ffmpeg");
    if (!ffmpeg) throw ScenarioError("video", ffmpegMissingReason());
    QProgressDialog progress(tr("Rendering the video…"), tr("Cancel"), 0, 1, this);
    progress.setWindowTitle(tr("Export video"));
    progress.setWindowModality(Qt::WindowModal);  // setValue runs the event loop: the live run
    progress.setMinimumDuration(0);               // and its window go on while frames render
    progress.setAutoClose(false);
    progress.setAutoReset(false);
    progress.show();
    const ReplayResult r = recordReplay(replay_, v, t0, t1, *ffmpeg, [&](long done, long total) {
      progress.setMaximum(int(total));
      progress.setValue(int(done));
      progress.setLabelText(tr("Rendering frame %1 of %2 (t = %3 s)")
                                .arg(done)
                                .arg(total)
                                .arg(t0 + double(done) / v.fps, 0, 'f', 2));
      return !progress.wasCanceled();
    });
    last_seconds_ = r.seconds;
    cancelled_ = !r.written;
    return r.written;
  } catch (const std::exception& e) {
    error_ = QString::fromStdString(e.what());
    return false;
  }
}

void VideoExportDialog::accept() {
  const QString path = path_->text().trimmed();
  // Settings that would be refused are refused before any question about the file.
  try {
    checkedSettings();
  } catch (const std::exception& e) {
    message_->setText(QString::fromStdString(e.what()));
    return;
  }
  QString status;
  if (!path.isEmpty() && !confirmExport(this, {path}, keep_, &status)) {
    message_->setText(status);
    return;
  }
  if (exportVideo()) return QDialog::accept();
  message_->setText(cancelled_ ? tr("Cancelled: no file was written.") : error_);
}

}  // namespace implab::ui
