#include "undo_history_dock.h"

#include <QStyledItemDelegate>
#include <QUndoStack>
#include <QUndoView>

namespace implab::ui {

namespace {
// Rows after the current one are what Redo would bring back: drawn greyed.
class RedoRowsGreyed : public QStyledItemDelegate {
 public:
  RedoRowsGreyed(QUndoStack* stack, QObject* parent) : QStyledItemDelegate(parent), stack_(stack) {}

 protected:
  void initStyleOption(QStyleOptionViewItem* option, const QModelIndex& index) const override {
    QStyledItemDelegate::initStyleOption(option, index);
    if (index.row() > stack_->index())
      option->palette.setColor(QPalette::Text,
                               option->palette.color(QPalette::Disabled, QPalette::Text));
  }

 private:
  QUndoStack* stack_;
};
}  // namespace

UndoHistoryDock::UndoHistoryDock(QUndoStack* stack, QWidget* parent)
    : QDockWidget(tr("History"), parent), view_(new QUndoView(stack, this)) {
  setObjectName("history");  // saveState / restoreState
  view_->setEmptyLabel(tr("Scenario as loaded"));
  view_->setToolTip(tr("Click a row to go back (or forward) to it; Ctrl+Z / Ctrl+Shift+Z step"));
  view_->setItemDelegate(new RedoRowsGreyed(stack, view_));
  view_->setMinimumWidth(240);
  setWidget(view_);
}

}  // namespace implab::ui
