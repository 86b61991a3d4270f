// One undoable change of the scenario made by the user: a slider drag, a typed value, a button
// ("critical", "Paper values"), a wall drag or toggle, a plant switch. It holds the whole scenario
// before (A) and after (B), so undo restores A exactly (every field, per-axis values and values no
// control can show) and redo restores B. Both go through the one event path (the apply function
// the main window gives: SimRunner::setScenario), so undoing during a run is itself a live change
// recorded in the timeline.
//
// A drag is one command: the changes made during one gesture (gesture ≥ 0, from a mouse press to
// its release) merge into the first, which keeps its A and takes the latest B. A gesture that ends
// where it began leaves no command (obsolete).
#pragma once

#include <QString>
#include <QUndoCommand>
#include <functional>

#include "implab/scenario.h"

namespace implab::ui {

// "Kt 90 → 45 N/m", "Move wall to x = 0.25 m", "Wall off", "Plant analytic → box2d"; several
// parameters are joined with ", " (or counted and named when there are many). A non-empty label
// names the change and the parameters follow it ("Paper values: 6 parameters"). Empty when
// nothing differs.
QString describeChange(const Scenario& before, const Scenario& after, const QString& label = {});

class ScenarioCommand : public QUndoCommand {
 public:
  // Applies a scenario as a live change; false when refused (the reason is shown by it).
  using Apply = std::function<bool(const Scenario&)>;
  static constexpr int kMergeId = 0x5ce1;

  // The change is already live when the command is made: the first redo (QUndoStack::push) does
  // nothing. gesture < 0: never merges.
  // k: the experiment's step at which the change took effect (a branch drops what came after).
  ScenarioCommand(Scenario before, Scenario after, QString label, long gesture, Apply apply,
                  long k = 0);

  // Each applies its scenario as a live change. Both ran before, so neither should be refused;
  // if one were, the stack still moves and the panel shows the reason.
  void undo() override;
  void redo() override;
  int id() const override { return gesture_ >= 0 ? kMergeId : -1; }
  bool mergeWith(const QUndoCommand* other) override;

  const Scenario& before() const { return before_; }
  const Scenario& after() const { return after_; }
  long gesture() const { return gesture_; }
  const QString& label() const { return label_; }
  long k() const { return k_; }
  long lastK() const { return last_k_; }  // a merged gesture's last change's step

 private:
  Scenario before_, after_;
  QString label_;
  long gesture_;
  Apply apply_;
  long k_;            // a merged gesture keeps its first change's
  long last_k_;       // and its last change's
  bool live_ = true;  // after_ is what runs (pushed, or redone)
};

}  // namespace implab::ui
