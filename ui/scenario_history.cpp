#include "scenario_history.h"

#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QAction>
#include <QEvent>
#include <QUndoStack>
#include <QWidget>
#include <vector>

namespace implab::ui {

namespace {
const QKeySequence kRedoKeys[] = {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z),
                                  QKeySequence(Qt::CTRL | Qt::Key_Y)};

}  // namespace

ScenarioHistory::ScenarioHistory(ScenarioCommand::Apply apply, QObject* parent)
    : QObject(parent), stack_(new QUndoStack(this)), apply_(std::move(apply)) {
  stack_->setUndoLimit(kMaxCommands);
}

void ScenarioHistory::record(const Scenario& before, const Scenario& after, const QString& label,
                             long k) {
  auto* cmd = new ScenarioCommand(before, after, label, open_ ? gesture_ : -1, apply_, k);
  if (cmd->text().isEmpty()) {  // no parameter differs
    delete cmd;
    return;
  }
  stack_->push(cmd);  // merges into the open gesture's command, if it is on top
}

void ScenarioHistory::clear() { stack_->clear(); }

void ScenarioHistory::dropAfter(long k, const Scenario& at_k) {
  std::vector<const ScenarioCommand*> kept;
  bool changed = stack_->index() < stack_->count();  // a redo history goes too
  for (int i = 0; i < stack_->index(); ++i) {
    const auto* c = static_cast<const ScenarioCommand*>(stack_->command(i));
    if (c->k() <= k) {
      kept.push_back(c);
      changed = changed || c->lastK() > k;
    } else {
      changed = true;
    }
  }
  if (!changed) return;
  std::vector<ScenarioCommand*> rebuilt;
  for (size_t i = 0; i < kept.size(); ++i) {
    const ScenarioCommand* c = kept[i];
    // A gesture cut at k ends where the branch began.
    const Scenario& after =
        c->lastK() <= k ? c->after() : (i + 1 < kept.size() ? kept[i + 1]->before() : at_k);
    auto* cmd = new ScenarioCommand(c->before(), after, c->label(), c->gesture(), apply_, c->k());
    if (cmd->text().isEmpty()) {  // cut at its first change: nothing of it is left
      delete cmd;
      continue;
    }
    rebuilt.push_back(cmd);
  }
  stack_->clear();
  for (ScenarioCommand* c : rebuilt) stack_->push(c);  // already live: the push applies nothing
}

void ScenarioHistory::watchPanel(QWidget* panel) {
  // The handle's drag (sliderPressed/Released, also when set from code) and the mouse held on
  // the groove, whose page steps repeat (mouse events).
  for (QAbstractSlider* s : panel->findChildren<QAbstractSlider*>()) {
    connect(s, &QAbstractSlider::sliderPressed, this, &ScenarioHistory::beginGesture);
    connect(s, &QAbstractSlider::sliderReleased, this, &ScenarioHistory::endGesture);
    s->installEventFilter(this);
  }
  for (QAbstractSpinBox* b : panel->findChildren<QAbstractSpinBox*>()) b->installEventFilter(this);
}

void ScenarioHistory::watchDrags(QWidget* view) { view->installEventFilter(this); }

bool ScenarioHistory::eventFilter(QObject* watched, QEvent* event) {
  switch (event->type()) {
    case QEvent::MouseButtonPress: beginGesture(); break;
    case QEvent::MouseButtonRelease: endGesture(); break;
    default: break;
  }
  return QObject::eventFilter(watched, event);
}

void ScenarioHistory::beginGesture() {
  if (open_) return;
  open_ = true;
  ++gesture_;
}

void ScenarioHistory::endGesture() {
  if (!open_) return;
  open_ = false;
  ++gesture_;
}

QAction* ScenarioHistory::createUndoAction(QObject* parent) const {
  QAction* a = stack_->createUndoAction(parent, tr("Undo"));
  a->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Z));
  a->setShortcutContext(Qt::WindowShortcut);
  return a;
}

QAction* ScenarioHistory::createRedoAction(QObject* parent) const {
  QAction* a = stack_->createRedoAction(parent, tr("Redo"));
  a->setShortcuts(QList<QKeySequence>(std::begin(kRedoKeys), std::end(kRedoKeys)));
  a->setShortcutContext(Qt::WindowShortcut);
  return a;
}

}  // namespace implab::ui
