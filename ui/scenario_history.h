// The undo history of the user's scenario changes: a QUndoStack of ScenarioCommands, and what
// makes a drag one command. The main window records each change it applied (record) and clears
// the history when a new experiment starts (a preset or a file: undo does not cross it).
//
// Gestures: a slider's handle held down, a mouse press on a slider (its groove's page steps
// repeat), on a spin box (its arrows repeat) or on a watched view (the wall's drag and turn in the
// arm view) opens a gesture; the release closes it. The changes made while a gesture is open merge
// into one command.
//
// Keys: Ctrl+Z and Ctrl+Shift+Z / Ctrl+Y are the window's even when a numeric field has the focus
// (its line edit would otherwise take them for its own text undo).
#pragma once

#include <QObject>

#include "scenario_command.h"

class QAction;
class QUndoStack;
class QWidget;

namespace implab::ui {

class ScenarioHistory : public QObject {
  Q_OBJECT
 public:
  static constexpr int kMaxCommands = 1000;  // the oldest are dropped beyond (2 scenarios each)

  ScenarioHistory(ScenarioCommand::Apply apply, QObject* parent);

  QUndoStack* stack() const { return stack_; }
  // A change the user made, already applied; nothing when before and after hold the same values.
  // k: the experiment's step it took effect at.
  void record(const Scenario& before, const Scenario& after, const QString& label = {}, long k = 0);
  void clear();
  // A branch at step k: the changes made after k belong to the discarded future, so undo and
  // redo no longer reach them (nor the redo history, as after any new change). A gesture that
  // went on past k (a wall drag scrubbed into) keeps its part up to k: its end becomes the
  // scenario at k, the next kept change's starting point, or `at_k` when none follows.
  void dropAfter(long k, const Scenario& at_k);

  // Sliders and spin boxes inside `panel` open gestures (their fields leave Ctrl+Z to the window:
  // FieldShortcuts).
  void watchPanel(QWidget* panel);
  // A mouse press on `view` opens a gesture, its release closes it.
  void watchDrags(QWidget* view);
  bool inGesture() const { return open_; }

  // Edit > Undo / Redo, with the command's text ("Undo Kt 90 → 45 N/m") and the keys.
  QAction* createUndoAction(QObject* parent) const;
  QAction* createRedoAction(QObject* parent) const;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void beginGesture();
  void endGesture();

  QUndoStack* stack_;
  ScenarioCommand::Apply apply_;
  long gesture_ = 0;  // +1 at every begin and end, so no two gestures share a number
  bool open_ = false;
};

}  // namespace implab::ui
