#include "field_shortcuts.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QEvent>
#include <QKeyEvent>
#include <QLineEdit>
#include <QWidget>

namespace implab::ui {

namespace {
// A Ctrl or Alt key that one of the window's actions has as a shortcut, and not a field's own
// editing key.
bool isWindowShortcut(QWidget* window, const QKeyEvent* e) {
  if (!(e->modifiers() & (Qt::ControlModifier | Qt::AltModifier))) return false;  // typing
  for (QKeySequence::StandardKey own :
       {QKeySequence::Copy, QKeySequence::Cut, QKeySequence::Paste, QKeySequence::SelectAll})
    if (e->matches(own)) return false;
  const QKeySequence key(e->keyCombination());
  for (const QAction* a : window->findChildren<QAction*>())
    if (a->shortcuts().contains(key)) return true;  // enabled or not: the window decides
  return false;
}
}  // namespace

FieldShortcuts::FieldShortcuts(QWidget* window) : QObject(window), window_(window) {}

void FieldShortcuts::watch(QWidget* panel) {
  for (QAbstractSpinBox* b : panel->findChildren<QAbstractSpinBox*>()) b->installEventFilter(this);
  for (QLineEdit* e : panel->findChildren<QLineEdit*>()) e->installEventFilter(this);
}

bool FieldShortcuts::eventFilter(QObject* watched, QEvent* event) {
  // Not overridden: the window's shortcut fires instead of the field's own binding.
  if (event->type() == QEvent::ShortcutOverride &&
      isWindowShortcut(window_, static_cast<QKeyEvent*>(event))) {
    event->ignore();
    return true;
  }
  return QObject::eventFilter(watched, event);
}

}  // namespace implab::ui
