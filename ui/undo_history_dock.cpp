#include "undo_history_dock.h"

#include <QUndoView>

namespace implab::ui {

UndoHistoryDock::UndoHistoryDock(QUndoStack* stack, QWidget* parent)
    : QDockWidget(tr("History"), parent), view_(new QUndoView(stack, this)) {
  setObjectName("history");  // saveState / restoreState
  view_->setEmptyLabel(tr("Scenario as loaded"));
  view_->setToolTip(tr("Click a row to go back (or forward) to it; Ctrl+Z / Ctrl+Shift+Z step"));
  view_->setMinimumWidth(260);
  setWidget(view_);
}

}  // namespace implab::ui
