#include "runs_table.h"

#include <QAbstractTableModel>
#include <QAction>
#include <QCheckBox>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QShortcut>
#include <QSortFilterProxyModel>
#include <QStyle>
#include <QTableView>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "app_settings.h"
#include "implab/metrics.h"
#include "kept_runs.h"

namespace implab::ui {

namespace {
constexpr int kSortRole = Qt::UserRole;

const MetricColumn* metricInfo(const std::string& name) {
  for (const MetricColumn& c : implab::metricColumns())
    if (name == c.name) return &c;
  return nullptr;
}

// "settling_time_s" → "settling" over "time" over "[s]": the words and the unit on lines of their
// own, so that the default pane shows every column without scrolling (on one line the headers
// made the table about twice as wide as its values). Three lines are the header's height anyway
// ("max", "penetration", "[m]"); with the unit beside the second word ("force [N]") the run's
// length had no room left.
QString metricHeader(const std::string& name) {
  QString label = QString::fromStdString(name);
  for (const char* suffix : {"_n", "_s", "_m"})
    if (label.endsWith(suffix)) label.chop(2);
  const MetricColumn* info = metricInfo(name);
  const QString unit =
      info && *info->unit ? QStringLiteral("[%1]").arg(QString::fromUtf8(info->unit)) : QString();
  const qsizetype split = label.indexOf('_');
  if (split < 0) return unit.isEmpty() ? label : label + '\n' + unit;
  QString rest = label.mid(split + 1).replace('_', ' ');
  if (!unit.isEmpty()) rest += '\n' + unit;
  return label.left(split) + '\n' + rest;
}

double sortNumber(const nlohmann::json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_array() && !v.empty() && v[0].is_number()) return v[0].get<double>();
  return NAN;
}

// Numbers by value, empty values (NaN) last whichever the order, words as text.
class NumericSortProxy : public QSortFilterProxyModel {
 public:
  using QSortFilterProxyModel::QSortFilterProxyModel;

 protected:
  bool lessThan(const QModelIndex& a, const QModelIndex& b) const override {
    const QVariant va = a.data(kSortRole), vb = b.data(kSortRole);
    if (va.typeId() == QMetaType::Double && vb.typeId() == QMetaType::Double) {
      const double x = va.toDouble(), y = vb.toDouble();
      const bool descending = sortOrder() == Qt::DescendingOrder;
      if (std::isnan(x) || std::isnan(y))
        return descending ? std::isnan(x) && !std::isnan(y) : !std::isnan(x) && std::isnan(y);
      return x < y;
    }
    return QString::localeAwareCompare(va.toString(), vb.toString()) < 0;
  }
};
// QHeaderView widens every section by an arrow's room (its height and a margin) while sorting is
// enabled, though only the sorted section draws one: that room is kept for the sorted section
// alone, so that the seven metrics fit the pane at the default window size.
class CompactHeader : public QHeaderView {
 public:
  using QHeaderView::QHeaderView;

 protected:
  QSize sectionSizeFromContents(int logical) const override {
    QSize size = QHeaderView::sectionSizeFromContents(logical);
    if (isSortIndicatorShown() && logical != sortIndicatorSection())
      size.rwidth() -= size.height() + style()->pixelMetric(QStyle::PM_HeaderMargin, nullptr, this);
    return size;
  }
};
}  // namespace

// The kept runs as a table model; rebuilt whenever the list changes (its columns may too).
class KeptRunsModel : public QAbstractTableModel {
 public:
  explicit KeptRunsModel(KeptRuns* runs, QObject* parent)
      : QAbstractTableModel(parent), runs_(runs) {
    rebuild();
    connect(runs_, &KeptRuns::changed, this, [this] {
      beginResetModel();
      rebuild();
      endResetModel();
    });
    connect(runs_, &KeptRuns::visibilityChanged, this, [this](int id, bool) {
      for (int r = 0; r < rowCount({}); ++r)
        if (runs_->runs()[r].id == id) emit dataChanged(index(r, 0), index(r, 0));
    });
  }
  std::string keyOf(int column) const {
    if (column == RunsTable::kLengthColumn) return "length_s";
    if (const std::string* p = param(column)) return *p;
    if (const std::string* m = metric(column)) return *m;
    return {};
  }
  int columnOf(const std::string& key) const {
    if (key == "length_s") return RunsTable::kLengthColumn;
    for (size_t i = 0; i < params_.size(); ++i)
      if (params_[i] == key) return RunsTable::kFirstParameterColumn + int(i);
    const auto& m = KeptRuns::metricColumns();
    for (size_t i = 0; i < m.size(); ++i)
      if (m[i] == key) return RunsTable::kFirstParameterColumn + int(params_.size() + i);
    return -1;
  }
  int rowCount(const QModelIndex& parent) const override {
    return parent.isValid() ? 0 : int(runs_->runs().size());
  }
  int columnCount(const QModelIndex& parent) const override {
    return parent.isValid() ? 0
                            : RunsTable::kFirstParameterColumn +
                                  int(params_.size() + KeptRuns::metricColumns().size());
  }
  QVariant headerData(int section, Qt::Orientation o, int role) const override {
    if (o != Qt::Horizontal) return {};
    if (role == Qt::DisplayRole) {
      if (section == RunsTable::kRunColumn) return tr("run");
      if (section == RunsTable::kLengthColumn) return tr("length\n[s]");
      if (const std::string* p = param(section)) {
        const ParamKey* k = findParameterKey(*p);
        QString h = KeptRuns::shortLabel(*p);
        if (k && *k->unit) h += QStringLiteral(" [%1]").arg(QString::fromUtf8(k->unit));
        return h;
      }
      if (const std::string* m = metric(section)) return metricHeader(*m);
    }
    if (role == Qt::ToolTipRole) {
      if (section == RunsTable::kRunColumn)
        return tr("the check box shows or hides the run's traces; double-click the name to rename");
      if (section == RunsTable::kLengthColumn)
        return tr(
            "length_s: the time the run's metrics cover, from t = 0 (or its last reset) to "
            "when it was kept; runs of different lengths are not alike");
      if (const std::string* p = param(section)) {
        const ParamKey* k = findParameterKey(*p);
        return QString::fromStdString(*p + (k ? std::string(": ") + k->help : ""));
      }
      if (const std::string* m = metric(section)) {
        const MetricColumn* c = metricInfo(*m);
        return QString::fromStdString(*m + (c ? std::string(": ") + c->help : ""));
      }
    }
    return {};
  }
  QVariant data(const QModelIndex& i, int role) const override {
    if (!i.isValid() || i.row() >= rowCount({})) return {};
    const KeptRun& r = runs_->runs()[i.row()];
    const int c = i.column();
    if (c == RunsTable::kRunColumn) {  // shown or not, its colour and its name, in one cell
      if (role == Qt::CheckStateRole) return r.visible ? Qt::Checked : Qt::Unchecked;
      if (role == Qt::DisplayRole || role == Qt::EditRole || role == kSortRole) return r.name;
      if (role == Qt::DecorationRole) return r.colour;
      if (role == Qt::ToolTipRole) {
        QString tip = r.name + '\n' + tr("check to show its traces; double-click to rename");
        if (!r.changes.empty()) tip += '\n' + tr("changed during the run:");
        for (const ParameterChange& ch : r.changes)
          tip += QStringLiteral("\n%1 %2 → %3 at %4 s")
                     .arg(KeptRuns::shortLabel(ch.key), KeptRuns::valueText(ch.from),
                          KeptRuns::valueText(ch.to), QString::number(ch.t, 'g', 10));
        return tip;
      }
      return {};
    }
    if (c == RunsTable::kLengthColumn) {
      if (role == Qt::DisplayRole) return QString::number(r.length_s, 'f', 2);
      if (role == kSortRole) return r.length_s;
      if (role == Qt::TextAlignmentRole) return int(Qt::AlignRight | Qt::AlignVCenter);
      if (role == Qt::ToolTipRole) return tr("%1 s").arg(r.length_s, 0, 'g', 10);
      return {};
    }
    if (const std::string* p = param(c)) {
      const nlohmann::json v = getParameter(r.final_values, *findParameterKey(*p));
      const QString changes = KeptRuns::changesOf(r, *p);
      // The value in force at the end, marked when it changed during the run.
      if (role == Qt::DisplayRole) return KeptRuns::valueText(v) + (changes.isEmpty() ? "" : "*");
      if (role == Qt::ToolTipRole && !changes.isEmpty())
        return tr("%1 changed during the run (the metrics cover both values):\n%2")
            .arg(KeptRuns::shortLabel(*p), changes);
      if (role == kSortRole) {
        const double x = sortNumber(v);
        return std::isnan(x) ? QVariant(KeptRuns::valueText(v)) : QVariant(x);
      }
      if (role == Qt::TextAlignmentRole) return int(Qt::AlignRight | Qt::AlignVCenter);
      return {};
    }
    if (const std::string* m = metric(c)) {
      const double v = metricValue(r.metrics, *m).value_or(NAN);
      if (role == Qt::DisplayRole)
        return std::isnan(v) ? QStringLiteral("—") : QString::number(v, 'g', 4);
      if (role == kSortRole) return v;
      if (role == Qt::TextAlignmentRole) return int(Qt::AlignRight | Qt::AlignVCenter);
      if (role == Qt::ToolTipRole && r.metrics.status != RunStatus::kOk)
        return QString::fromStdString(r.metrics.message);
      return {};
    }
    return {};
  }
  Qt::ItemFlags flags(const QModelIndex& i) const override {
    Qt::ItemFlags f = QAbstractTableModel::flags(i);
    if (i.column() == RunsTable::kRunColumn) f |= Qt::ItemIsUserCheckable | Qt::ItemIsEditable;
    return f;
  }
  bool setData(const QModelIndex& i, const QVariant& v, int role) override {
    if (!i.isValid() || i.row() >= rowCount({})) return false;
    const int id = runs_->runs()[i.row()].id;
    if (i.column() == RunsTable::kRunColumn && role == Qt::CheckStateRole) {
      runs_->setVisible(id, v.toInt() == Qt::Checked);
      return true;
    }
    if (i.column() == RunsTable::kRunColumn && role == Qt::EditRole) {
      runs_->rename(id, v.toString());
      return true;
    }
    return false;
  }

 private:
  void rebuild() { params_ = runs_->parameterColumns(); }
  const std::string* param(int c) const {
    const int k = c - RunsTable::kFirstParameterColumn;
    return k >= 0 && k < int(params_.size()) ? &params_[k] : nullptr;
  }
  const std::string* metric(int c) const {
    const int k = c - RunsTable::kFirstParameterColumn - int(params_.size());
    const auto& m = KeptRuns::metricColumns();
    return k >= 0 && k < int(m.size()) ? &m[k] : nullptr;
  }

  KeptRuns* runs_;
  std::vector<std::string> params_;
};

RunsTable::RunsTable(KeptRuns* runs, QAction* keep, QAction* auto_keep, QWidget* parent,
                     bool remember_columns)
    : QWidget(parent), runs_(runs), remember_columns_(remember_columns) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(2, 2, 2, 2);
  root->setSpacing(2);
  auto* bar = new QHBoxLayout;
  auto* title = new QLabel(tr("<b>Kept runs</b>"), this);
  bar->addWidget(title);
  auto* keep_button = new QToolButton(this);
  keep_button->setDefaultAction(keep);
  keep_button->setToolButtonStyle(Qt::ToolButtonTextOnly);
  bar->addWidget(keep_button);
  auto* auto_box = new QCheckBox(auto_keep->text(), this);
  auto_box->setChecked(auto_keep->isChecked());
  connect(auto_box, &QCheckBox::toggled, auto_keep, &QAction::setChecked);
  connect(auto_keep, &QAction::toggled, auto_box, &QCheckBox::setChecked);
  bar->addWidget(auto_box);
  auto* remove = new QPushButton(tr("Remove"), this);
  remove->setToolTip(tr("Remove the selected kept runs (Delete)"));
  auto* save = new QPushButton(tr("Export CSV…"), this);
  bar->addWidget(remove);
  bar->addWidget(save);
  status_ = new QLabel(this);
  status_->setEnabled(false);
  bar->addWidget(status_);
  bar->addStretch(1);
  root->addLayout(bar);

  model_ = new KeptRunsModel(runs, this);
  proxy_ = new NumericSortProxy(this);
  proxy_->setSourceModel(model_);
  proxy_->setSortRole(kSortRole);
  view_ = new QTableView(this);
  view_->setHorizontalHeader(new CompactHeader(Qt::Horizontal, view_));
  QFont header_font = view_->horizontalHeader()->font();  // a header of two or three lines
  header_font.setPointSizeF(header_font.pointSizeF() * 0.9);
  view_->horizontalHeader()->setFont(header_font);
  view_->setModel(proxy_);
  view_->setSortingEnabled(true);
  view_->sortByColumn(-1, Qt::AscendingOrder);  // kept order until a header is clicked
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  view_->verticalHeader()->hide();
  view_->verticalHeader()->setDefaultSectionSize(view_->fontMetrics().height() + 6);
  view_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  // No stretched last section: Qt sizes it from a viewport measured before the table's frame and
  // scroll bars settle, which pushed it past the edge and brought up a scroll bar by itself.
  view_->horizontalHeader()->setStretchLastSection(false);
  // A name can be long ("Kt 90→45 @10.56 s +2 changes"): fitNameColumn keeps it from pushing
  // the metrics out of view.
  view_->horizontalHeader()->setSectionResizeMode(kRunColumn, QHeaderView::Fixed);
  connect(runs_, &KeptRuns::changed, this, &RunsTable::fitNameColumn);
  connect(view_->horizontalHeader(), &QHeaderView::sectionResized, this, [this](int section) {
    if (section != kRunColumn) fitNameColumn();
  });
  view_->viewport()->installEventFilter(this);
  // Right-click a header: show or hide columns (a narrow pane need not scroll sideways).
  view_->horizontalHeader()->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(view_->horizontalHeader(), &QHeaderView::customContextMenuRequested, this,
          &RunsTable::chooseColumns);
  if (remember_columns_)
    for (const QString& k : AppSettings().hiddenRunColumns()) hidden_.insert(k);
  connect(proxy_, &QAbstractItemModel::modelReset, this, &RunsTable::applyHiddenColumns);
  applyHiddenColumns();
  fitNameColumn();
  view_->setAlternatingRowColors(true);
  root->addWidget(view_, 1);

  auto* del = new QShortcut(QKeySequence::Delete, view_, nullptr, nullptr, Qt::WidgetShortcut);
  connect(del, &QShortcut::activated, this, &RunsTable::removeSelected);
  connect(remove, &QPushButton::clicked, this, &RunsTable::removeSelected);
  connect(save, &QPushButton::clicked, this, &RunsTable::exportCsv);
  auto showPending = [this](int n) {
    status_->setText(n > 0 ? tr("replaying %n run(s)…", "", n) : QString());
  };
  connect(runs_, &KeptRuns::pendingChanged, this, showPending);
  connect(runs_, &KeptRuns::failed, this, [this](const QString& m) { status_->setText(m); });
}

bool RunsTable::eventFilter(QObject* watched, QEvent* event) {
  if (watched == view_->viewport() && event->type() == QEvent::Resize) fitNameColumn();
  return QWidget::eventFilter(watched, event);
}

void RunsTable::fitNameColumn() {
  QHeaderView* header = view_->horizontalHeader();
  const QFontMetrics fm = view_->fontMetrics();
  const int extra = 3 * fm.height() + 12;  // the check box, the colour swatch, the margins
  int want = header->sectionSizeHint(kRunColumn);
  for (const KeptRun& r : runs_->runs())
    want = std::max(want, fm.horizontalAdvance(r.name) + extra);
  int others = 0;
  for (int c = 0; c < header->count(); ++c)
    if (c != kRunColumn && !header->isSectionHidden(c)) others += header->sectionSize(c);
  const int least = fm.horizontalAdvance(QStringLiteral("Kt=1000 Dt=20")) + extra;
  const int width = std::min(want, std::max(least, view_->viewport()->width() - others));
  if (header->sectionSize(kRunColumn) != width) header->resizeSection(kRunColumn, width);
}

int RunsTable::columnOf(const std::string& key) const { return model_->columnOf(key); }

std::string RunsTable::keyOf(int column) const { return model_->keyOf(column); }

bool RunsTable::columnShown(const std::string& key) const {
  const int c = columnOf(key);
  return c >= 0 && !view_->isColumnHidden(c);
}

void RunsTable::setColumnShown(const std::string& key, bool shown) {
  const QString k = QString::fromStdString(key);
  if (key.empty() || shown == !hidden_.contains(k)) return;
  if (shown)
    hidden_.remove(k);
  else
    hidden_.insert(k);
  saveHiddenColumns();
  applyHiddenColumns();
}

void RunsTable::saveHiddenColumns() const {
  if (!remember_columns_) return;
  QStringList keys(hidden_.begin(), hidden_.end());
  keys.sort();
  AppSettings().setHiddenRunColumns(keys);
}

void RunsTable::applyHiddenColumns() {
  for (int c = 0; c < model_->columnCount({}); ++c)
    view_->setColumnHidden(
        c, c != kRunColumn && hidden_.contains(QString::fromStdString(model_->keyOf(c))));
  fitNameColumn();
}

void RunsTable::chooseColumns(const QPoint& at) {
  QMenu menu(this);
  bool any_hidden = false;
  for (int c = 0; c < model_->columnCount({}); ++c) {
    const std::string key = model_->keyOf(c);
    if (key.empty()) continue;  // the run's own column stays
    QString label = model_->headerData(c, Qt::Horizontal, Qt::DisplayRole).toString();
    label.replace('\n', ' ');
    QAction* a = menu.addAction(label);
    a->setCheckable(true);
    a->setChecked(!view_->isColumnHidden(c));
    a->setToolTip(model_->headerData(c, Qt::Horizontal, Qt::ToolTipRole).toString());
    any_hidden = any_hidden || view_->isColumnHidden(c);
    connect(a, &QAction::toggled, this, [this, key](bool on) { setColumnShown(key, on); });
  }
  menu.addSeparator();
  QAction* all = menu.addAction(tr("Show all columns"));
  all->setEnabled(any_hidden);
  connect(all, &QAction::triggered, this, [this] {
    hidden_.clear();
    saveHiddenColumns();
    applyHiddenColumns();
  });
  menu.setToolTipsVisible(true);
  menu.exec(view_->horizontalHeader()->mapToGlobal(at));
}

int RunsTable::idAtRow(int row) const {
  const QModelIndex src = proxy_->mapToSource(proxy_->index(row, 0));
  return src.isValid() ? runs_->runs()[src.row()].id : 0;
}

void RunsTable::removeSelected() {
  std::vector<int> ids;
  for (const QModelIndex& i : view_->selectionModel()->selectedRows())
    ids.push_back(idAtRow(i.row()));
  for (int id : ids) runs_->remove(id);
}

void RunsTable::exportCsv() {
  const QString path =
      chooseSavePath(this, tr("Export kept runs"), "runs.csv", tr("CSV files (*.csv)"));
  if (path.isEmpty()) return;
  try {
    runs_->writeCsv(QFile::encodeName(path).toStdString());
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Cannot export"), QString::fromStdString(e.what()));
  }
}

}  // namespace implab::ui
