#include "sweep_panel.h"

#include <QComboBox>
#include <QCursor>
#include <QDoubleSpinBox>
#include <QDoubleValidator>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>
#include <QToolTip>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <thread>

#include "app_settings.h"
#include "display_unit.h"
#include "export.h"
#include "implab/atomic_file.h"
#include "implab/batch_engine.h"
#include "implab/event.h"
#include "implab/sweep_job.h"
#include "sweep_map_view.h"

namespace implab::ui {

namespace {
constexpr int kPollMs = 50;
const char* const kNone = "(none)";

// The keys an axis can sweep: numeric ones that a cell's click can load into the live run (so not
// sim.step or sim.duration; the panel's own field sets the runs' duration).
bool axisKey(const ParamKey& k) {
  return (k.type == KeyType::kNumber || k.type == KeyType::kAxes) && changeableDuringARun(k.key);
}

QString fmt(double v) { return QString::number(v, 'g', 5); }

QString metricText(const RunMetrics& m, const MetricColumn& c) {
  const auto v = metricValue(m, c.name);
  if (!v || !std::isfinite(*v)) return QStringLiteral("–");
  return QString("%1 %2").arg(fmt(*v), QString::fromUtf8(c.unit));
}
}  // namespace

SweepPanel::SweepPanel(QWidget* parent) : QWidget(parent), clock_(new QElapsedTimer) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(6, 6, 6, 6);
  auto* grid = new QGridLayout;
  grid->setHorizontalSpacing(4);
  x_ = buildAxis(tr("X"), false, grid, 0);
  y_ = buildAxis(tr("Y"), true, grid, 2);
  root->addLayout(grid);

  auto* row = new QHBoxLayout;
  duration_ = new QDoubleSpinBox(this);
  duration_->setRange(0.01, 3600.0);
  duration_->setDecimals(2);
  duration_->setValue(15.0);
  duration_->setSuffix(" s");
  duration_->setToolTip(tr("Simulated time of each run"));
  metric_ = new QComboBox(this);
  for (const MetricColumn& c : metricColumns())
    metric_->addItem(QString("%1 [%2]").arg(c.name, *c.unit ? c.unit : "-"), QString(c.name));
  metric_->setCurrentIndex(std::max(0, metric_->findData("impact_peak_n")));
  metric_->setToolTip(tr("The metric the map shows (core/MODEL.md defines each)"));
  row->addWidget(new QLabel(tr("duration")));
  row->addWidget(duration_);
  row->addSpacing(12);
  row->addWidget(new QLabel(tr("metric")));
  row->addWidget(metric_, 1);
  root->addLayout(row);

  auto* runrow = new QHBoxLayout;
  run_ = new QPushButton(tr("Run sweep"), this);
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setEnabled(false);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  status_ = new QLabel(this);
  runrow->addWidget(run_);
  runrow->addWidget(cancel_);
  runrow->addWidget(progress_, 1);
  root->addLayout(runrow);
  root->addWidget(status_);
  error_ = new QLabel(this);
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #c0392b;");
  error_->hide();
  root->addWidget(error_);

  map_ = new SweepMapView(this);
  root->addWidget(map_, 1);

  auto* exports = new QHBoxLayout;
  auto* png = new QPushButton(tr("Export PNG…"), this);
  auto* svg = new QPushButton(tr("Export SVG…"), this);
  auto* csv = new QPushButton(tr("Export CSV…"), this);
  exports->addStretch(1);
  for (QPushButton* b : {png, svg, csv}) exports->addWidget(b);
  root->addLayout(exports);

  timer_ = new QTimer(this);
  timer_->setInterval(kPollMs);
  connect(timer_, &QTimer::timeout, this, &SweepPanel::poll);
  connect(run_, &QPushButton::clicked, this, [this] { startSweep(); });
  connect(cancel_, &QPushButton::clicked, this, &SweepPanel::cancelSweep);
  connect(metric_, &QComboBox::currentIndexChanged, this, [this] { recolour(); });
  connect(map_, &SweepMapView::cellHovered, this, &SweepPanel::hover);
  connect(map_, &SweepMapView::cellClicked, this, [this](int ix, int iy) {
    if (const auto sc = cellScenario(ix, iy)) emit pointChosen(*sc);
  });
  connect(png, &QPushButton::clicked, this,
          [this] { exportDialog(tr("PNG images (*.png)"), "png"); });
  connect(svg, &QPushButton::clicked, this,
          [this] { exportDialog(tr("SVG drawings (*.svg)"), "svg"); });
  connect(csv, &QPushButton::clicked, this, [this] { exportDialog(tr("CSV (*.csv)"), "csv"); });

  // Kt × Ke by default: the question the map answers first.
  x_.key->setCurrentIndex(x_.key->findText("impedance.kt"));
  x_.start->setText("10");
  x_.stop->setText("1000");
  y_.key->setCurrentIndex(y_.key->findText("wall.ke"));
  y_.start->setText("100");
  y_.stop->setText("100000");
  x_.scale->setCurrentIndex(1);
  y_.scale->setCurrentIndex(1);
}

SweepPanel::~SweepPanel() = default;

SweepPanel::AxisControls SweepPanel::buildAxis(const QString& title, bool optional,
                                               QGridLayout* grid, int row) {
  AxisControls a;
  a.key = new QComboBox(this);
  if (optional) a.key->addItem(kNone);
  for (const ParamKey& k : parameterKeys())
    if (axisKey(k)) a.key->addItem(k.key);
  a.start = new QLineEdit(this);
  a.stop = new QLineEdit(this);
  for (QLineEdit* e : {a.start, a.stop}) {
    e->setValidator(new QDoubleValidator(e));
    e->setMaximumWidth(90);
  }
  a.unit = new QLabel(this);
  a.unit->setMinimumWidth(44);
  a.scale = new QComboBox(this);
  a.scale->addItems({tr("linear"), tr("log")});
  a.count = new QSpinBox(this);
  a.count->setRange(1, 400);
  a.count->setValue(24);
  // Two lines per axis, so the panel fits a narrow dock: the key, then its range.
  grid->addWidget(new QLabel(title), row, 0);
  grid->addWidget(a.key, row, 1, 1, 6);
  grid->addWidget(new QLabel(tr("from")), row + 1, 0);
  grid->addWidget(a.start, row + 1, 1);
  grid->addWidget(new QLabel(tr("to")), row + 1, 2);
  grid->addWidget(a.stop, row + 1, 3);
  grid->addWidget(a.unit, row + 1, 4);
  grid->addWidget(a.scale, row + 1, 5);
  grid->addWidget(a.count, row + 1, 6);
  a.count->setSuffix(tr(" values"));
  a.count->setToolTip(tr("Number of values along this axis, both ends included"));
  AxisControls* self = optional ? &y_ : &x_;
  connect(a.key, &QComboBox::currentIndexChanged, this, [this, self] { keyChosen(*self); });
  return a;
}

void SweepPanel::keyChosen(AxisControls& a) {
  const std::string key = a.key->currentText().toStdString();
  const ParamKey* k = findParameterKey(key);
  const bool on = k != nullptr;
  for (QWidget* w : std::initializer_list<QWidget*>{a.start, a.stop, a.scale, a.count})
    w->setEnabled(on);
  a.unit->setText(on ? displayUnit(k->unit) : QString());
  if (!on) return;
  // A range around the live value: a decade each way for gains, ±50% otherwise.
  const double v = axisNumber(live_, key);
  const bool positive = std::isfinite(v) && v > 0.0 && k->min >= 0.0;
  const double lo = positive ? std::max(k->min, v / 10) : std::max(k->min, v - 0.5 * std::abs(v));
  const double hi = positive ? std::min(k->max, v * 10) : std::min(k->max, v + 0.5 * std::abs(v));
  a.start->setText(fmt(lo > 0 || !positive ? lo : v / 10));
  a.stop->setText(fmt(hi));
  a.scale->setCurrentIndex(positive && lo > 0 ? 1 : 0);
}

std::string SweepPanel::gridSpec(const AxisControls& a) const {
  const QString key = a.key->currentText();
  const QString kind = a.scale->currentIndex() == 1 ? "log:" : "";
  return QString("%1=%2%3:%4:%5")
      .arg(key, kind, a.start->text(), a.stop->text())
      .arg(a.count->value())
      .toStdString();
}

void SweepPanel::setLiveScenario(const Scenario& sc) {
  live_ = sc;
  updateLive();
}

void SweepPanel::updateLive() {
  if (!spec_ || spec_->axes.empty()) return map_->setLivePoint(std::nullopt);
  const bool two = spec_->axes.size() == 2;
  const std::string& xk = spec_->axes.back().key;
  const double x = axisNumber(live_, xk);
  const double y = two ? axisNumber(live_, spec_->axes.front().key) : 0.0;
  map_->setLivePoint(std::isfinite(x) && std::isfinite(y) ? std::optional<QPointF>(QPointF(x, y))
                                                          : std::nullopt);
}

void SweepPanel::showError(const QString& text) {
  error_->setText(text);
  error_->setVisible(!text.isEmpty());
}

bool SweepPanel::startSweep() {
  cancelSweep();
  auto spec = std::make_unique<SweepSpec>();
  try {
    spec->base = live_;
    setParameter(spec->base, "sim.duration", duration_->value());
    validate(spec->base);
    const bool two = y_.key->currentText() != kNone;
    if (two) spec->axes.push_back(parseGridSpec(gridSpec(y_), spec->base));
    spec->axes.push_back(parseGridSpec(gridSpec(x_), spec->base));
    validateSweep(*spec);
  } catch (const ScenarioError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  showError({});
  // The map's axes from the grid itself, so cells sit on the values that ran.
  const std::string metric = metric_->currentData().toString().toStdString();
  showSweep(*map_, *spec, metric);
  nx_ = int(spec->axes.back().size());
  ny_ = spec->axes.size() == 2 ? int(spec->axes.front().size()) : 1;
  rows_.assign(size_t(nx_) * size_t(ny_), std::nullopt);
  cancelled_ = failed_ = false;
  recolour();

  SweepOptions opts;
  opts.jobs = std::max(1, int(std::thread::hardware_concurrency()) - 1);
  opts.low_priority = true;
  opts.chunk = int(batchLanes());  // one batch of lanes a work item: cells appear steadily
  spec_ = std::move(spec);
  updateLive();
  job_ = std::make_unique<SweepJob>(*spec_, opts);
  progress_->setRange(0, int(job_->total()));
  progress_->setValue(0);
  clock_->start();
  run_->setEnabled(false);
  cancel_->setEnabled(true);
  status_->setText(tr("running on %1 worker(s)…").arg(opts.jobs));
  timer_->start();
  return true;
}

void SweepPanel::cancelSweep() {
  if (!job_) return;
  job_->cancel();
  poll();
}

bool SweepPanel::running() const { return job_ && !job_->finished(); }

void SweepPanel::poll() {
  if (!job_) return;
  const bool finished = job_->finished();  // read before draining: no row can follow it then
  const int metric = metric_->currentIndex();
  const MetricColumn& col = metricColumns()[size_t(std::max(0, metric))];
  for (SweepRow& r : job_->drain()) {
    setSweepRow(*map_, *spec_, r, col.name);
    if (size_t(r.run) < rows_.size()) rows_[size_t(r.run)] = std::move(r);
  }
  const long done = job_->done(), total = job_->total();
  progress_->setValue(int(done));
  const double s = clock_->elapsed() * 1e-3;
  const double rate = s > 0 ? done / s : 0.0;
  if (finished) {
    timer_->stop();
    const QString err = QString::fromStdString(job_->error());
    if (!err.isEmpty()) showError(err);
    cancelled_ = job_->cancelled();
    failed_ = !err.isEmpty();
    status_->setText(
        job_->cancelled()
            ? tr("cancelled after %1 of %2 runs (%3 s)").arg(done).arg(total).arg(s, 0, 'f', 1)
            : tr("%1 runs in %2 s (%3 runs/s)").arg(done).arg(s, 0, 'f', 1).arg(rate, 0, 'f', 1));
    job_.reset();
    run_->setEnabled(true);
    cancel_->setEnabled(false);
    return;
  }
  const double eta = rate > 0 ? (total - done) / rate : 0.0;
  status_->setText(tr("%1 / %2 runs · %3 runs/s · ETA %4 s")
                       .arg(done)
                       .arg(total)
                       .arg(rate, 0, 'f', 1)
                       .arg(eta, 0, 'f', 0));
}

void SweepPanel::recolour() {
  const int metric = metric_->currentIndex();
  if (metric < 0) return;
  const MetricColumn& col = metricColumns()[size_t(metric)];
  map_->setMetric(QString::fromUtf8(col.name), QString::fromUtf8(col.unit));
  for (const auto& r : rows_)
    if (r && spec_) setSweepRow(*map_, *spec_, *r, col.name);
}

std::optional<Scenario> SweepPanel::cellScenario(int ix, int iy) const {
  if (!spec_ || ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return std::nullopt;
  const long run = long(iy) * nx_ + ix;
  const std::vector<nlohmann::json> values = sweepPoint(*spec_, run);
  Scenario sc = live_;  // the live run with the cell's two values, as the sliders would set them
  try {
    for (size_t a = 0; a < values.size(); ++a) setParameter(sc, spec_->axes[a].key, values[a]);
  } catch (const ScenarioError&) {
    return std::nullopt;
  }
  return sc;
}

void SweepPanel::hover(int ix, int iy) {
  if (!spec_ || ix < 0) return QToolTip::hideText();
  const long run = long(iy) * nx_ + ix;
  const std::vector<nlohmann::json> values = sweepPoint(*spec_, run);
  QString text;
  for (size_t a = values.size(); a-- > 0;) {
    const ParamKey* k = findParameterKey(spec_->axes[a].key);
    const QString v = values[a].is_number() ? fmt(values[a].get<double>())
                                            : QString::fromStdString(sweepValueText(values[a]));
    text += QString("%1 = %2 %3\n")
                .arg(QString::fromStdString(spec_->axes[a].key), v,
                     k ? displayUnit(k->unit) : QString());
  }
  const auto& r = size_t(run) < rows_.size() ? rows_[size_t(run)] : std::nullopt;
  if (!r) {
    text += tr("not run yet");
  } else {
    text += tr("status: %1").arg(runStatusName(r->metrics.status));
    if (!r->metrics.message.empty())
      text += "\n" + QString::fromStdString(r->metrics.message).left(200);
    if (r->metrics.status != RunStatus::kRefused)
      for (const MetricColumn& c : metricColumns())
        text += QString("\n%1: %2").arg(c.name, metricText(r->metrics, c));
  }
  text += tr("\n(click: load this point into the live run)");
  QToolTip::showText(QCursor::pos(), text, map_);
}

void SweepPanel::exportFigure(const QString& path) {
  const QSize size(1100, 900);
  saveFigure(path, size, tr("Impedance Lab sweep map"),
             [this](QPainter* p, const QRectF& r) { map_->paintMap(*p, r); });
}

long SweepPanel::runsDone() const {
  return long(
      std::count_if(rows_.begin(), rows_.end(), [](const auto& r) { return r.has_value(); }));
}

void SweepPanel::requireSweep() const {
  if (!spec_) throw std::runtime_error("no sweep to export yet: run one first");
}

std::string SweepPanel::csvText(long* rows) const {
  requireSweep();
  std::string csv = sweepCsvHeader(*spec_);
  *rows = 0;
  for (const auto& r : rows_) {
    if (!r) continue;
    appendSweepCsvRow(&csv, *r);
    ++*rows;
  }
  return csv;
}

long SweepPanel::exportCsv(const QString& path) {
  long rows = 0;
  const std::string csv = csvText(&rows);
  writeFileAtomically(path.toStdString(), csv);
  return rows;
}

// Before an export of a sweep that is not complete: the question with its numbers (what: "the
// %1 finished rows", "the map of the %1 finished runs"). False, said in the status line, when none
// finished or the user declines.
bool SweepPanel::confirmIncomplete(const QString& path, long done, const QString& what) {
  const long total = runsTotal();
  if (done >= total) return true;
  const QString name = QFileInfo(path).fileName();
  const QString how = running()    ? tr("The sweep is still running: %1 of %2 runs are done.")
                      : cancelled_ ? tr("The sweep was cancelled after %1 of %2 runs.")
                      : failed_    ? tr("The sweep stopped on an error after %1 of %2 runs.")
                                   : tr("The sweep has %1 of %2 runs.");
  if (done == 0) {
    QMessageBox::warning(this, tr("Nothing to export"),
                         how.arg(done).arg(total) + tr(" Nothing was written to '%1'.").arg(name));
    status_->setText(tr("nothing exported: none of the %1 runs had finished").arg(total));
    return false;
  }
  const auto answer = QMessageBox::question(
      this, tr("Export an incomplete sweep?"),
      how.arg(done).arg(total) + tr(" Export %1 to '%2'?").arg(what.arg(done), name),
      QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes);
  if (answer == QMessageBox::Yes) return true;
  status_->setText(tr("not exported to %1: %2 of %3 runs finished").arg(path).arg(done).arg(total));
  return false;
}

// The status line after an export of `done` of the sweep's runs.
void SweepPanel::sayExported(const QString& path, long done) {
  const long total = runsTotal();
  status_->setText(done < total ? tr("exported %1 of %2 runs to %3").arg(done).arg(total).arg(path)
                                : tr("saved %1").arg(path));
}

bool SweepPanel::exportCsvInteractive(const QString& path) {
  try {
    if (job_) poll();  // the rows finished by now
    long rows = 0;
    const std::string csv = csvText(&rows);  // these bytes, whatever arrives while asking
    if (!confirmIncomplete(path, rows, tr("the %1 finished rows"))) return false;
    writeFileAtomically(path.toStdString(), csv);
    sayExported(path, rows);
    return true;
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Export failed"), QString::fromStdString(e.what()));
    return false;
  }
}

bool SweepPanel::exportFigureInteractive(const QString& path) {
  try {
    requireSweep();
    if (job_) poll();
    if (!confirmIncomplete(path, runsDone(), tr("the map of the %1 finished runs"))) return false;
    if (job_) poll();  // what arrived while asking (the question's event loop polls too) is drawn
    exportFigure(path);
    sayExported(path, runsDone());
    return true;
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Export failed"), QString::fromStdString(e.what()));
    return false;
  }
}

void SweepPanel::exportDialog(const QString& filter, const QString& suffix) {
  const QString path = chooseSavePath(this, tr("Export sweep"), "sweep." + suffix, filter);
  if (path.isEmpty()) return;
  if (suffix == "csv")
    exportCsvInteractive(path);
  else
    exportFigureInteractive(path);
}

}  // namespace implab::ui
