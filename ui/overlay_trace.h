// A trace drawn over the live plots (a kept run): its points and how it is drawn. Shared by the
// kept-run store, which makes them, and the plot panel, which draws them.
#pragma once

#include <QColor>
#include <QString>
#include <memory>
#include <vector>

namespace implab::ui {

struct OverlayPoint {
  double t;     // [s]
  float x, y;   // end effector X, Y [m]
  float force;  // |f| [N]
};

struct OverlayTrace {
  int id = 0;  // stable while the trace exists
  QString name;
  QColor colour;
  bool visible = true;
  std::shared_ptr<const std::vector<OverlayPoint>> points;  // in time order
};

}  // namespace implab::ui
