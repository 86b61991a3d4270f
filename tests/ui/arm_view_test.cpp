// The scene's wall label keeps clear of the arm: with the end effector where the label would be
// (beside the wall's rotate handle), it moves to a side the links leave free.
#include "arm_view.h"

#include <gtest/gtest.h>

#include <QImage>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "implab/arm_model.h"
#include "implab/inverse_kinematics.h"
#include "implab/scenario_io.h"

namespace implab::ui {
namespace {

// The least distance from the segment a–b to the rectangle r, from points every 0.25 px.
double distance(const QPointF& a, const QPointF& b, const QRectF& r) {
  double least = 1e300;
  const int n = std::max(1, int(std::hypot(b.x() - a.x(), b.y() - a.y()) * 4));
  for (int i = 0; i <= n; ++i) {
    const QPointF q = a + (b - a) * (double(i) / n);
    const double dx = std::max({r.left() - q.x(), 0.0, q.x() - r.right()});
    const double dy = std::max({r.top() - q.y(), 0.0, q.y() - r.bottom()});
    least = std::min(least, std::hypot(dx, dy));
  }
  return least;
}

// The snapshot of the arm with its end effector at x [m] (elbow up or down as the IK gives).
Snapshot armAt(const ArmParams& arm, const Eigen::Vector2d& x) {
  Snapshot s;
  s.joints.q = inverseKinematicsPosition(arm, x);
  const ArmTrig t = ArmTrig::of(s.joints.q);
  s.x = forwardKinematics(arm, t);
  s.elbow = elbowPosition(arm, t);
  s.pd = s.pr = s.x;
  return s;
}

QRectF paintWith(ArmView& v, const Snapshot& s) {
  v.setFrame(s, std::nullopt);
  QImage img(v.size(), QImage::Format_ARGB32);
  QPainter p(&img);
  v.paintScene(p, 1.0);
  return v.wallLabelRect();
}

TEST(ArmView, TheWallLabelKeepsClearOfTheArm) {
  ArmView v;
  v.resize(760, 640);
  const Scenario sc = builtinScenario("paper");
  v.setScenario(sc);
  v.fitWorkspace();
  const ViewTransform& view = v.transform();
  auto screen = [&](const Eigen::Vector2d& w) { return view.toScreen(QPointF(w(0), w(1))); };
  const double half_width = std::max(6.0, 0.012 * view.scale) / 2;  // the links' stroke

  // At the start the arm is far from the handle: the label above right of it, as always.
  Simulator sim(sc);
  const QPointF h = v.rotateHandleOnScreen();
  const QRectF first = paintWith(v, sim.snapshot());
  ASSERT_FALSE(first.isEmpty());
  EXPECT_NEAR(first.left(), h.x() + 12, 1e-9);
  EXPECT_LT(first.bottom(), h.y());

  // The end effector in the middle of that label, then near its ends (where the arm reaches).
  int tried = 0;
  for (const double f : {0.5, 0.1, 0.9}) {
    const QPointF at(first.left() + f * first.width(), first.center().y());
    const QPointF w = view.toWorld(at);
    bool clamped = false;
    inverseKinematicsPosition(sc.arm, Eigen::Vector2d(w.x(), w.y()), &clamped);
    if (clamped) continue;
    ++tried;
    const Snapshot s = armAt(sc.arm, Eigen::Vector2d(w.x(), w.y()));
    ASSERT_NEAR(screen(s.x).x(), at.x(), 0.5);
    const QRectF box = paintWith(v, s);
    ASSERT_FALSE(box.isEmpty());
    EXPECT_GT(distance(screen(Eigen::Vector2d::Zero()), screen(s.elbow), box), half_width) << f;
    EXPECT_GT(distance(screen(s.elbow), screen(s.x), box), half_width) << f;
    EXPECT_LT(std::abs(box.center().x() - h.x()), box.width());  // still beside the handle
  }
  EXPECT_GE(tried, 2);
}

}  // namespace
}  // namespace implab::ui
