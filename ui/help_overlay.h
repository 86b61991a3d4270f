// F1: a translucent sheet over the window listing the keys and mouse actions; any key or click
// closes it.
#pragma once

#include <QWidget>

namespace implab::ui {

class HelpOverlay : public QWidget {
  Q_OBJECT
 public:
  explicit HelpOverlay(QWidget* parent);
  void toggle();

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override { hide(); }
  void keyPressEvent(QKeyEvent*) override { hide(); }
};

}  // namespace implab::ui
