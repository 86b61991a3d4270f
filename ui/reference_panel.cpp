#include "reference_panel.h"

#include <QFile>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>

#include "implab/scenario.h"
#include "reference_mapping_dialog.h"

namespace implab::ui {

namespace {
QString lowered(const std::string& s) { return QString::fromStdString(s).trimmed().toLower(); }

QString value(double v, const char* unit) {
  return QStringLiteral("%1 %2").arg(QString::number(v, 'g', 4), QLatin1String(unit));
}
}  // namespace

ReferencePanel::ReferencePanel(QWidget* parent) : QWidget(parent) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(6, 2, 6, 2);
  root->setSpacing(1);
  auto* top = new QHBoxLayout;
  title_ = new QLabel(this);
  title_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  title_->setWordWrap(true);  // a long name must not widen the window
  clear_ = new QPushButton(tr("Clear reference"), this);
  top->addWidget(title_, 1);
  top->addWidget(clear_);
  root->addLayout(top);
  figures_ = new QLabel(this);
  figures_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  figures_->setWordWrap(true);
  root->addWidget(figures_);
  error_ = new QLabel(this);
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #c0392b; font-weight: bold;");
  error_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  root->addWidget(error_);
  connect(clear_, &QPushButton::clicked, this, &ReferencePanel::clear);
  clear();
}

const ReferenceCurve* ReferencePanel::reference() const {
  return comparison_ ? &comparison_->reference() : nullptr;
}

bool ReferencePanel::hasStandardNames(const std::vector<std::string>& names) {
  bool time = false, data = false;
  for (const std::string& n : names) {
    const QString l = lowered(n);
    time = time || l == "t" || l == "time";
    data = data || l == "x" || l == "y" || l == "fx" || l == "fy";
  }
  return time && data;
}

bool ReferencePanel::loadInteractive(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) {
    refuse(tr("Reference '%1' cannot be read: %2").arg(path, f.errorString()));
    return false;
  }
  const QByteArray bytes = f.readAll();
  const std::vector<std::string> names = csvColumnNames(bytes.toStdString());
  if (hasStandardNames(names)) return load(path);
  QStringList cols;
  for (const std::string& n : names) cols << QString::fromStdString(n);
  if (cols.isEmpty()) {
    refuse(tr("Reference '%1': the file is empty (a header line is needed)").arg(path));
    return false;
  }
  ReferenceMappingDialog dlg(QFileInfo(path).fileName(), cols, QString::fromUtf8(bytes), this);
  if (dlg.exec() != QDialog::Accepted) return false;
  return load(path, dlg.map());
}

bool ReferencePanel::load(const QString& path, const ReferenceColumnMap& map) {
  try {
    ReferenceCurve ref = loadReferenceCsv(QFile::encodeName(path).toStdString(), map);
    comparison_.emplace(std::move(ref));
  } catch (const ScenarioError& e) {
    refuse(QString::fromStdString(e.what()));
    return false;
  }
  file_ = path;
  have_fed_ = false;
  refusal_.clear();
  error_->hide();
  clear_->setEnabled(true);
  const ReferenceCurve& r = comparison_->reference();
  QStringList cols;
  for (RefQuantity q : r.quantities) cols << QLatin1String(refQuantityName(q));
  title_->setText(tr("<b>Reference</b> %1 (dashed): %2 rows, t = %3 to %4 s, %5; run − "
                     "reference at its times:")
                      .arg(QFileInfo(path).fileName().toHtmlEscaped())
                      .arg(r.t.size())
                      .arg(r.t.front(), 0, 'g', 6)
                      .arg(r.t.back(), 0, 'g', 6)
                      .arg(cols.join(", ")));
  title_->setToolTip(path);
  figures_->show();
  show();
  showFigures();
  emit referenceChanged();
  return true;
}

void ReferencePanel::clear() {
  const bool had = comparison_.has_value();
  comparison_.reset();
  file_.clear();
  have_fed_ = false;
  title_->setText(tr("<b>Reference</b>: none (File > Load reference curve…)"));
  figures_->clear();
  figures_->hide();
  clear_->setEnabled(false);
  refusal_.clear();
  error_->hide();
  hide();  // nothing to show until a reference is loaded, or refused
  if (had) emit referenceChanged();
}

void ReferencePanel::refuse(const QString& why) {
  refusal_ = why;
  error_->setText(tr("Reference not loaded (nothing changed): %1").arg(why));
  error_->show();
  show();
}

void ReferencePanel::compareWith(const std::deque<Snapshot>& rows, bool force) {
  if (!comparison_) return;
  if (!force && since_update_.isValid() && since_update_.elapsed() < kMinUpdateMs) return;
  since_update_.restart();
  size_t start = 0;
  if (have_fed_) {
    // Go on after the last row fed if it is still there unchanged; else (a reset, a branch) over.
    const auto it = std::lower_bound(rows.begin(), rows.end(), fed_t_,
                                     [](const Snapshot& s, double t) { return s.t < t; });
    if (it != rows.end() && it->t == fed_t_ && it->step == fed_step_ && it->x == fed_x_ &&
        it->f == fed_f_) {
      start = size_t(it - rows.begin()) + 1;
    } else {
      comparison_->restart();
      have_fed_ = false;
    }
  }
  for (size_t i = start; i < rows.size(); ++i) comparison_->add(rows[i]);
  if (!rows.empty() && start < rows.size()) {
    const Snapshot& last = rows.back();
    have_fed_ = true;
    fed_t_ = last.t;
    fed_step_ = last.step;
    fed_x_ = last.x;
    fed_f_ = last.f;
  }
  showFigures();
}

std::vector<ColumnError> ReferencePanel::errors() const {
  return comparison_ ? comparison_->errors() : std::vector<ColumnError>{};
}

QString ReferencePanel::figuresText() const { return figures_->text(); }

void ReferencePanel::showFigures() {
  QStringList parts;
  for (const ColumnError& e : errors()) {
    const char* unit = refQuantityUnit(e.quantity);
    if (e.samples == 0) {
      parts << tr("%1: no reference time inside the run yet").arg(refQuantityName(e.quantity));
      continue;
    }
    parts << tr("%1: RMS %2, max %3 at t = %4 s (%5 samples)")
                 .arg(QLatin1String(refQuantityName(e.quantity)), value(e.rms, unit),
                      value(e.max, unit))
                 .arg(e.t_max, 0, 'f', 3)
                 .arg(e.samples);
  }
  figures_->setText(parts.join(QLatin1Char('\n')));
}

}  // namespace implab::ui
