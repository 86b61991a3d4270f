#include "measure_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <atomic>
#include <mutex>

#include "app_settings.h"
#include "bode_figure.h"
#include "export.h"
#include "implab/run_log.h"
#include "implab/scenario.h"

namespace implab::ui {

// What the measuring thread and the dialog share: the thread writes the outcome, then sets done.
struct MeasureDialog::Job {
  std::atomic<double> progress{0.0};
  std::atomic<bool> cancel{false}, done{false};
  std::mutex mtx;  // guards the outcome until done is seen
  std::optional<ImpedanceMeasurement> result;
  std::string error;
};

namespace {
QDoubleSpinBox* spin(QWidget* parent, double lo, double hi, int decimals, const QString& suffix) {
  auto* s = new QDoubleSpinBox(parent);
  s->setRange(lo, hi);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  s->setAlignment(Qt::AlignRight);
  return s;
}

const char* const kFitRows[] = {"mass", "damping", "stiffness"};
const char* const kFitUnits[] = {"kg", "N·s/m", "N/m"};
}  // namespace

MeasureDialog::MeasureDialog(std::function<Scenario()> current, QWidget* parent,
                             std::function<QString()> keep)
    : QDialog(parent), current_(std::move(current)), keep_(std::move(keep)) {
  setWindowTitle(tr("Measure impedance"));
  auto* root = new QHBoxLayout(this);
  auto* left_widget = new QWidget(this);
  left_widget->setFixedWidth(400);  // the same width before and after a result
  auto* left = new QVBoxLayout(left_widget);
  left->setContentsMargins(0, 0, 0, 0);
  root->addWidget(left_widget, 0);

  // ---- the probe's settings: the CLI's options, with units --------------------------------
  auto* probe_box = new QGroupBox(tr("Force probe (free space: wall off, Pd held)"), this);
  auto* form = new QFormLayout(probe_box);
  axis_ = new QComboBox(probe_box);
  axis_->addItems({tr("X"), tr("Y")});
  probe_ = new QComboBox(probe_box);
  probe_->addItems({tr("chirp (exponential sweep)"), tr("step")});
  amplitude_ = spin(probe_box, 0.001, 1000.0, 3, " N");
  sweep_ = spin(probe_box, 1.0, 600.0, 1, " s");
  f0_ = spin(probe_box, 0.001, 500.0, 3, " Hz");
  f1_ = spin(probe_box, 0.01, 500.0, 2, " Hz");
  tail_auto_ = new QCheckBox(tr("auto: 8 decay times 2Mt/Dt"), probe_box);
  tail_ = spin(probe_box, 0.0, 600.0, 1, " s");
  points_ = new QSpinBox(probe_box);
  points_->setRange(2, 10000);
  points_->setAlignment(Qt::AlignRight);
  form->addRow(tr("Axis"), axis_);
  form->addRow(tr("Probe"), probe_);
  form->addRow(tr("Amplitude"), amplitude_);
  form->addRow(tr("Sweep duration"), sweep_);
  f0_->setToolTip(tr("The chirp's start frequency, and the low end of the Bode plot"));
  f1_->setToolTip(tr("The chirp's end frequency, and the high end of the Bode plot"));
  form->addRow(tr("From f0"), f0_);
  form->addRow(tr("To f1"), f1_);
  auto* tail_row = new QHBoxLayout;
  tail_row->addWidget(tail_, 1);
  tail_row->addWidget(tail_auto_);
  form->addRow(tr("Record after"), tail_row);
  form->addRow(tr("Bode points"), points_);
  left->addWidget(probe_box);
  setOptions(MeasureOptions{});
  connect(probe_, &QComboBox::currentIndexChanged, this, &MeasureDialog::updateEnabled);
  connect(tail_auto_, &QCheckBox::toggled, this, &MeasureDialog::updateEnabled);

  // ---- run ------------------------------------------------------------------------------------
  auto* run_row = new QHBoxLayout;
  measure_ = new QPushButton(tr("Measure"), this);
  measure_->setDefault(true);
  cancel_ = new QPushButton(tr("Cancel"), this);
  export_ = new QPushButton(tr("Export…"), this);
  export_->setToolTip(tr("Bode data CSV, its JSON record (probe and fit) and the plot as PNG"));
  run_row->addWidget(measure_);
  run_row->addWidget(cancel_);
  run_row->addWidget(export_);
  left->addLayout(run_row);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, 1000);
  bar_->setFormat("%p %");
  left->addWidget(bar_);
  status_ = new QLabel(tr("Measures the running scenario's current values."), this);
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  left->addWidget(status_);

  // ---- the fit beside the target --------------------------------------------------------------
  auto* fit_box = new QGroupBox(tr("Fitted F = M̂ ẍ + D̂ ẋ + K̂ x"), this);
  fit_grid_ = new QGridLayout(fit_box);
  const QString heads[] = {QString(), tr("fitted"), tr("target"), tr("deviation"), QString()};
  for (int c = 0; c < 5; ++c) {
    auto* h = new QLabel(QStringLiteral("<b>%1</b>").arg(heads[c]), fit_box);
    h->setAlignment(Qt::AlignRight);
    fit_grid_->addWidget(h, 0, c);
  }
  const QString names[] = {tr("M̂ / Mt"), tr("D̂ / Dt"), tr("K̂ / Kt")};
  for (int r = 0; r < 3; ++r) {
    fit_grid_->addWidget(new QLabel(names[r], fit_box), r + 1, 0);
    for (int c = 1; c <= 3; ++c) {
      auto* cell = new QLabel(QStringLiteral("—"), fit_box);
      cell->setAlignment(Qt::AlignRight);
      cell->setTextInteractionFlags(Qt::TextSelectableByMouse);
      fit_grid_->addWidget(cell, r + 1, c);
      fit_cells_.append(cell);
    }
    fit_grid_->addWidget(new QLabel(QString::fromUtf8(kFitUnits[r]), fit_box), r + 1, 4);
  }
  r2_ = new QLabel(fit_box);
  r2_->setWordWrap(true);
  r2_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  fit_grid_->addWidget(r2_, 4, 0, 1, 5);
  left->addWidget(fit_box);
  left->addStretch(1);

  plot_box_ = new QVBoxLayout;
  auto* placeholder = new QLabel(tr("The Bode plot appears here after a measurement."), this);
  placeholder->setAlignment(Qt::AlignCenter);
  placeholder->setEnabled(false);
  plot_ = placeholder;
  plot_box_->addWidget(plot_);
  root->addLayout(plot_box_, 1);

  timer_ = new QTimer(this);
  timer_->setInterval(50);
  connect(timer_, &QTimer::timeout, this, &MeasureDialog::poll);
  connect(measure_, &QPushButton::clicked, this, &MeasureDialog::start);
  connect(cancel_, &QPushButton::clicked, this, &MeasureDialog::cancel);
  connect(export_, &QPushButton::clicked, this, &MeasureDialog::exportDialog);
  updateEnabled();
  resize(1250, 720);
}

MeasureDialog::~MeasureDialog() {
  if (job_) job_->cancel = true;
  if (thread_.joinable()) thread_.join();
}

MeasureOptions MeasureDialog::options() const {
  MeasureOptions o;
  o.axis = axis_->currentIndex();
  o.probe = probe_->currentIndex() == 1 ? ProbeKind::kStep : ProbeKind::kChirp;
  o.amplitude = amplitude_->value();
  o.duration = sweep_->value();
  o.f0 = f0_->value();
  o.f1 = f1_->value();
  o.tail = tail_auto_->isChecked() ? -1.0 : tail_->value();
  o.points = points_->value();
  return o;
}

void MeasureDialog::setOptions(const MeasureOptions& o) {
  axis_->setCurrentIndex(o.axis);
  probe_->setCurrentIndex(o.probe == ProbeKind::kStep ? 1 : 0);
  amplitude_->setValue(o.amplitude);
  sweep_->setValue(o.duration);
  f0_->setValue(o.f0);
  f1_->setValue(o.f1);
  tail_auto_->setChecked(o.tail < 0.0);
  if (o.tail >= 0.0) tail_->setValue(o.tail);
  points_->setValue(o.points);
}

void MeasureDialog::updateEnabled() {
  const bool busy = running(), chirp = probe_->currentIndex() == 0;
  for (QWidget* w : std::initializer_list<QWidget*>{axis_, probe_, amplitude_, tail_auto_, points_})
    w->setEnabled(!busy);
  sweep_->setEnabled(!busy && chirp);
  for (QWidget* w : {f0_, f1_}) w->setEnabled(!busy);  // a step's Bode range too
  tail_->setEnabled(!busy && !tail_auto_->isChecked());
  measure_->setEnabled(!busy);
  cancel_->setEnabled(busy);
  export_->setEnabled(!busy && result_.has_value());
}

void MeasureDialog::start() {
  if (running()) return;
  if (thread_.joinable()) thread_.join();  // the last one has finished: its thread is done
  MeasureOptions opts = options();
  const Scenario sc = current_();
  auto job = std::make_shared<Job>();
  opts.on_progress = [job](double f) { job->progress = f; };
  opts.cancelled = [job] { return job->cancel.load(); };
  job_ = job;
  last_progress_ = 0.0;
  bar_->setValue(0);
  status_->setStyleSheet("");
  status_->setText(tr("Measuring along %1… (the live run goes on)").arg(axis_->currentText()));
  thread_ = std::thread([job, sc, opts] {
    std::optional<ImpedanceMeasurement> r;
    std::string error;
    try {
      r = measureImpedance(sc, opts);
    } catch (const std::exception& e) {  // bad options (ScenarioError) or an undetermined fit
      error = e.what();
    }
    {
      std::lock_guard lock(job->mtx);
      job->result = std::move(r);
      job->error = std::move(error);
    }
    job->done = true;
  });
  updateEnabled();
  timer_->start();
}

void MeasureDialog::cancel() {
  if (job_) job_->cancel = true;
}

double MeasureDialog::progress() const { return job_ ? job_->progress.load() : last_progress_; }

QString MeasureDialog::statusText() const { return status_->text(); }

void MeasureDialog::poll() {
  if (!job_) return;
  bar_->setValue(int(1000 * job_->progress.load()));
  if (job_->done) finish();
}

void MeasureDialog::finish() {
  timer_->stop();
  thread_.join();
  std::shared_ptr<Job> job = std::move(job_);
  job_.reset();
  last_progress_ = job->progress;
  std::lock_guard lock(job->mtx);
  bool ok = false;
  const char* warn = "color: #c0392b; font-weight: bold;";
  if (!job->error.empty()) {
    status_->setText(tr("Cannot measure: %1").arg(QString::fromStdString(job->error)));
    status_->setStyleSheet(warn);
  } else if (job->result->cancelled) {
    status_->setText(tr("Cancelled: no result (the previous one, if any, is kept)."));
    status_->setStyleSheet("color: #b9770e;");
  } else if (job->result->diverged) {
    status_->setText(
        tr("The measurement diverged: %1").arg(QString::fromStdString(job->result->message)));
    status_->setStyleSheet(warn);
  } else {
    result_ = std::move(job->result);
    bar_->setValue(1000);
    status_->setText(tr("Measured %1 samples over %2 s of record.")
                         .arg(result_->fit.samples)
                         .arg(result_->record, 0, 'f', 1));
    status_->setStyleSheet("");
    showResult();
    ok = true;
  }
  updateEnabled();
  emit finished(ok);
}

void MeasureDialog::showResult() {
  const ImpedanceMeasurement& m = *result_;
  const double fit[] = {m.fit.m, m.fit.d, m.fit.k};
  const double target[] = {m.target_m, m.target_d, m.target_k};
  for (int r = 0; r < 3; ++r) {
    fit_cells_[3 * r]->setText(QString::number(fit[r], 'g', 6));
    fit_cells_[3 * r + 1]->setText(QString::number(target[r], 'g', 6));
    const double dev = target[r] != 0.0 ? 100.0 * (fit[r] - target[r]) / target[r] : 0.0;
    fit_cells_[3 * r + 2]->setText(QStringLiteral("%1 %").arg(dev, 0, 'f', 2));
    fit_cells_[3 * r + 2]->setStyleSheet(std::abs(dev) > 5.0 ? "color: #c0392b;" : "");
  }
  QString fit_text = tr("r² = %1 over %2 samples (%3 probe, %4 N, along %5)")
                         .arg(m.fit.r2, 0, 'f', 6)
                         .arg(m.fit.samples)
                         .arg(m.probe.kind == ProbeKind::kStep ? tr("step") : tr("chirp"))
                         .arg(m.probe.amplitude)
                         .arg(m.probe.direction(0) != 0.0 ? "X" : "Y");
  const std::string warning = measurementWarning(m);
  if (!warning.empty())
    fit_text += QStringLiteral("<br><span style=\"color: #c0392b;\"><b>%1</b>: %2</span>")
                    .arg(tr("Not the impedance"), QString::fromStdString(warning).toHtmlEscaped());
  r2_->setText(fit_text);
  plot_box_->removeWidget(plot_);
  plot_->deleteLater();
  plot_ = new BodePlot(m, this);
  plot_box_->addWidget(plot_);
}

QStringList MeasureDialog::exportFiles(const QString& csv_path) {
  const QFileInfo info(csv_path);
  QStringList files{csv_path, info.path() + "/" + info.completeBaseName() + ".png"};
  const std::string record = recordPathBeside(QFile::encodeName(csv_path).toStdString());
  if (!record.empty()) files.prepend(QFile::decodeName(QByteArray::fromStdString(record)));
  return files;
}

QStringList MeasureDialog::exportTo(const QString& csv_path) {
  if (!result_) throw std::runtime_error("there is no measurement to export");
  const QStringList files = exportFiles(csv_path);  // before writing: the CSV is then a file
  writeMeasurement(QFile::encodeName(csv_path).toStdString(), *result_);  // the CLI's writer
  writeBodeFigure(files.back(), *result_);
  return files;
}

bool MeasureDialog::exportInteractive(const QString& csv_path) {
  try {
    QString status;
    if (!confirmExport(this, exportFiles(csv_path), keep_ ? keep_() : QString(), &status)) {
      status_->setText(status);
      return false;
    }
    const QStringList files = exportTo(csv_path);
    status_->setText(tr("Wrote %1").arg(files.join(", ")));
    status_->setStyleSheet("");
    return true;
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Export failed"), QString::fromStdString(e.what()));
    return false;
  }
}

void MeasureDialog::exportDialog() {
  // The dialog would ask about the CSV alone; exportInteractive asks once about every file.
  const QString path = chooseSavePath(this, tr("Export the measurement"), "bode.csv",
                                      tr("Bode data (*.csv)"), /*confirm_overwrite=*/false);
  if (path.isEmpty()) return;
  exportInteractive(path);
}

}  // namespace implab::ui
