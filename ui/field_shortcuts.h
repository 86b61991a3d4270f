// The window's shortcuts over the key bindings of its numeric fields. A QLineEdit claims some
// Ctrl keys for itself before the window's shortcuts see them: Ctrl+Z and Ctrl+Shift+Z (its own
// text undo), Ctrl+E (end of line, on X11), Ctrl+K, ... so that right after typing a value the
// window's Undo or Export did nothing. Watched fields let every Ctrl or Alt shortcut of the
// window's actions through, except the editing keys a field is for: copy, cut, paste, select all.
#pragma once

#include <QObject>

class QWidget;

namespace implab::ui {

class FieldShortcuts : public QObject {
 public:
  // `window`: whose actions' shortcuts (its own and its children's QActions) win.
  explicit FieldShortcuts(QWidget* window);
  // Every line edit and spin box in `panel` (a spin box hands its keys to its line edit, so both).
  void watch(QWidget* panel);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QWidget* window_;
};

}  // namespace implab::ui
