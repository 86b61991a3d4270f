// The History dock (View > History, Ctrl+H): the undo stack as a list, one row per change with its
// text ("Kt 90 → 45 N/m"), the current one selected. Clicking a row undoes or redoes up to it,
// each step a live change; the first row is the scenario as loaded.
#pragma once

#include <QDockWidget>

class QUndoStack;
class QUndoView;

namespace implab::ui {

class UndoHistoryDock : public QDockWidget {
  Q_OBJECT
 public:
  UndoHistoryDock(QUndoStack* stack, QWidget* parent = nullptr);
  QUndoView* view() const { return view_; }

 private:
  QUndoView* view_;
};

}  // namespace implab::ui
