// Shared fixtures for the widget tests: a main window on the paper scenario, waiting on the event
// loop, and settling the simulation thread's command queue.
#pragma once

#include <QAbstractButton>
#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QMessageBox>
#include <QThread>
#include <QTimer>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>

#include "implab/scenario_io.h"
#include "main_window.h"

namespace implab::ui::test {

// Runs the event loop until pred holds or the timeout passes.
inline bool waitUntil(const std::function<bool()>& pred, int timeout_ms = 20000) {
  QElapsedTimer t;
  t.start();
  while (!pred()) {
    if (t.elapsed() > timeout_ms) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 5);
    QThread::msleep(1);
  }
  return true;
}

// The paper scenario in a 1600 × 1000 window, without the user's saved settings.
inline std::unique_ptr<MainWindow> makeWindow(bool paused = false) {
  MainWindow::Options o;
  o.scenario = builtinScenario("paper");
  o.use_settings = false;
  o.start_paused = paused;
  auto w = std::make_unique<MainWindow>(o);
  w->resize(1600, 1000);
  w->show();
  QApplication::processEvents();
  return w;
}

// Settles the queue: every command posted so far is applied and its result published, and one
// frame pulled.
inline void settle(MainWindow& w) {
  w.runner().sync();
  w.runner().sync();
  w.tick();
}

// Runs n steps of the simulation and settles.
inline void steps(MainWindow& w, long n) {
  w.runner().stepBy(n);
  settle(w);
}

// Runs the command-line program (IMPLAB_CLI, set by the test target) with args; its exit code, or
// −1 when it did not exit normally.
inline int runCli(const std::string& args) {
  std::string cmd(IMPLAB_CLI);
  cmd += ' ';
  cmd += args;
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Answers the message boxes that `parent`'s children show while it lives, as a user would: it
// presses `button` in each (OK in a box without it: a warning), the timer's way the video export
// test presses Cancel on its progress dialog, and keeps each box's text, in order.
class AnswerMessageBoxes {
 public:
  AnswerMessageBoxes(QWidget* parent, QMessageBox::StandardButton button) {
    QObject::connect(&timer_, &QTimer::timeout, [this, parent, button] {
      for (QMessageBox* box : parent->findChildren<QMessageBox*>()) {
        if (!box->isVisible()) continue;  // a box answered is hidden at once
        texts << box->text();
        QAbstractButton* b = box->button(button);
        if (!b) b = box->button(QMessageBox::Ok);
        if (b)
          b->click();
        else
          box->reject();
      }
    });
    timer_.start(1);
  }
  QStringList texts;

 private:
  QTimer timer_;
};

// A file's bytes (empty when it cannot be read).
inline QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

}  // namespace implab::ui::test
