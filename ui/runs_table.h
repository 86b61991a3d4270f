// The Runs table: one row per kept run (kept_runs.h) with its visibility, its name (editable),
// its length (the time its metrics cover: runs kept at different times are not alike), the
// parameters that differ from the paper (the union over kept runs) and core's metrics, with
// units in the headers. Click a header to sort (numerically); Delete or the Remove button drops
// the selected runs; Export CSV writes the table. The buttons above it keep the current run and
// switch keeping at each slider release (actions the main window owns and hands in).
#pragma once

#include <QSet>
#include <QString>
#include <QWidget>
#include <string>

class QAction;
class QLabel;
class QSortFilterProxyModel;
class QTableView;

namespace implab::ui {

class KeptRuns;
class KeptRunsModel;

class RunsTable : public QWidget {
  Q_OBJECT
 public:
  // Column indices: 0 the run, 1 its length, then the parameters, then the metrics.
  static constexpr int kRunColumn = 0;     // the check box (traces shown), the colour, the name
  static constexpr int kLengthColumn = 1;  // the run's length [s] (columnOf("length_s"))
  static constexpr int kFirstParameterColumn = 2;

  // remember_columns: the hidden columns come from, and go to, the settings (AppSettings); off in
  // a window that does not use them (tests, profiling, screenshots).
  RunsTable(KeptRuns* runs, QAction* keep, QAction* auto_keep, QWidget* parent = nullptr,
            bool remember_columns = true);
  QTableView* view() const { return view_; }
  QSortFilterProxyModel* proxy() const { return proxy_; }
  // The column of a header key: "length_s", a parameter key (impedance.kt) or a metric
  // (peak_force_n); −1.
  int columnOf(const std::string& key) const;
  int idAtRow(int row) const;  // the kept run shown in a (sorted) row
  void removeSelected();
  void exportCsv();  // asks for a path
  // A column shown or hidden by its key (as columnOf), as the header's right-click menu does;
  // remembered between sessions, and kept when the columns change. The CSV keeps every column.
  void setColumnShown(const std::string& key, bool shown);
  bool columnShown(const std::string& key) const;
  std::string keyOf(int column) const;  // columnOf's inverse; empty for the run's column

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;  // the viewport's resizes

 private:
  // The name column: as wide as its longest name, but no wider than the room the other columns
  // leave, down to what a name of two gains needs ("Kt=1000 Dt=20"); a longer name elides, and
  // its tooltip has it whole.
  void fitNameColumn();
  void chooseColumns(const QPoint& at);  // the header's menu
  void applyHiddenColumns();             // after the model's columns changed
  void saveHiddenColumns() const;
  KeptRuns* runs_;
  KeptRunsModel* model_;
  QSortFilterProxyModel* proxy_;
  QTableView* view_;
  QLabel* status_;
  QSet<QString> hidden_;  // the hidden columns' keys
  bool remember_columns_;
};

}  // namespace implab::ui
