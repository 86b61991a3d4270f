#include "reference_mapping_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QRegularExpression>
#include <QTableWidget>
#include <QVBoxLayout>

namespace implab::ui {

namespace {
constexpr int kPreviewRows = 6;

const char* roleLabel(int role) {
  static const char* kLabels[] = {"time [s]", "x [m]", "y [m]", "fx [N]", "fy [N]"};
  return kLabels[role];
}

// The data lines of a CSV text, as core reads them: blank lines and '#' comments skipped.
QList<QStringList> previewRows(const QString& text, int n) {
  QList<QStringList> rows;
  for (const QString& line : text.split('\n')) {
    const QString t = line.trimmed();
    if (t.isEmpty() || t.startsWith('#')) continue;
    QStringList cells = t.split(',');
    for (QString& c : cells) c = c.trimmed();
    rows.append(cells);
    if (rows.size() > n) break;  // the header and n rows
  }
  return rows;
}
}  // namespace

int ReferenceMappingDialog::guessRole(const QString& name) {
  const QStringList tokens =
      name.toLower().split(QRegularExpression("[^a-z0-9]+"), Qt::SkipEmptyParts);
  auto has = [&](const char* t) { return tokens.contains(QLatin1String(t)); };
  if (has("t") || has("time")) return 0;
  const bool force = has("f") || has("force") || has("fx") || has("fy");
  if (has("fx") || (force && has("x"))) return 3;
  if (has("fy") || (force && has("y"))) return 4;
  if (has("x")) return 1;
  if (has("y")) return 2;
  return -1;
}

ReferenceMappingDialog::ReferenceMappingDialog(const QString& file, const QStringList& columns,
                                               const QString& text, QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(tr("Map the reference's columns"));
  auto* root = new QVBoxLayout(this);
  auto* intro = new QLabel(tr("<b>%1</b>: its header does not name the columns t (or time), x, y, "
                              "fx, fy. Choose which column holds what; x, y are the end "
                              "effector's position, fx, fy the force of the end effector.")
                               .arg(file.toHtmlEscaped()),
                           this);
  intro->setWordWrap(true);
  root->addWidget(intro);
  auto* form = new QFormLayout;
  for (int role = 0; role < kRoles; ++role) {
    auto* c = new QComboBox(this);
    c->addItem(tr("none"), QString());
    for (const QString& col : columns) c->addItem(col, col);
    combos_[role] = c;
    form->addRow(tr(roleLabel(role)), c);
  }
  for (const QString& col : columns) {  // the first column that looks like each role
    const int role = guessRole(col);
    if (role >= 0 && column(role).isEmpty()) setColumn(role, col);
  }
  root->addLayout(form);

  const QList<QStringList> rows = previewRows(text, kPreviewRows);
  auto* table = new QTableWidget(std::max<int>(0, int(rows.size()) - 1), int(columns.size()), this);
  table->setHorizontalHeaderLabels(columns);
  for (int r = 1; r < rows.size(); ++r)
    for (int c = 0; c < rows[r].size() && c < columns.size(); ++c)
      table->setItem(r - 1, c, new QTableWidgetItem(rows[r][c]));
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table->setMaximumHeight(200);
  root->addWidget(new QLabel(tr("The first rows:"), this));
  root->addWidget(table);

  message_ = new QLabel(this);
  message_->setStyleSheet("color: #c0392b; font-weight: bold;");
  message_->setWordWrap(true);
  message_->hide();
  root->addWidget(message_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &ReferenceMappingDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  root->addWidget(buttons);
}

QString ReferenceMappingDialog::column(int role) const {
  return combos_[role]->currentData().toString();
}

void ReferenceMappingDialog::setColumn(int role, const QString& name) {
  const int i = combos_[role]->findData(name);
  combos_[role]->setCurrentIndex(std::max(0, i));
}

QString ReferenceMappingDialog::message() const { return message_->text(); }

ReferenceColumnMap ReferenceMappingDialog::map() const {
  ReferenceColumnMap m;
  m.time = column(0).toStdString();
  for (int q = 0; q < kRefQuantities; ++q) {
    const QString c = column(q + 1);
    m.columns[q] = c.isEmpty() ? "-" : c.toStdString();  // "-": not read, even if named "x"
  }
  return m;
}

void ReferenceMappingDialog::accept() {
  QString why;
  bool any = false;
  for (int q = 1; q < kRoles; ++q) any = any || !column(q).isEmpty();
  if (column(0).isEmpty())
    why = tr("Choose the time column: a reference is compared at its times.");
  else if (!any)
    why = tr("Choose at least one data column (x, y, fx or fy).");
  if (!why.isEmpty()) {
    message_->setText(why);
    message_->show();
    return;  // the dialog stays open
  }
  message_->hide();
  message_->clear();
  QDialog::accept();
}

}  // namespace implab::ui
