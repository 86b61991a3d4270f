// The "Live changes" control: the policy and its number reach the simulation through the panel's
// one apply path (as events), and the timeline bar draws a ramp's extent and describes it.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QDoubleSpinBox>

#include "labeled_slider.h"
#include "parameter_panel.h"
#include "timeline_bar.h"
#include "window_fixture.h"

namespace implab::ui {
namespace {

using test::makeWindow;
using test::settle;

TEST(LivePolicyPanel, PolicyAndTauReachTheRunAndTheTimelineShowsTheRamp) {
  auto w = makeWindow(/*paused=*/true);
  ParameterPanel* p = w->parameters();
  EXPECT_EQ(p->livePolicy()->currentIndex(), 0);  // the paper's: instant
  EXPECT_FALSE(p->liveValue()->isEnabled());
  p->livePolicy()->setCurrentIndex(2);  // filter
  settle(*w);
  EXPECT_EQ(w->runner().scenario().live.policy, LivePolicy::kFilter);
  EXPECT_TRUE(p->liveValue()->isEnabled());
  EXPECT_EQ(p->liveValue()->suffix(), " s");
  p->liveValue()->setValue(0.2);
  settle(*w);
  EXPECT_EQ(w->runner().scenario().live.tau, 0.2);

  w->runner().stepBy(1000);
  settle(*w);
  Scenario sc = w->runner().scenario();
  sc.impedance.dt.setConstant(200);
  ASSERT_TRUE(w->apply(sc));  // the panel's path, as a slider does
  w->runner().stepBy(100);
  settle(*w);
  const auto& marks = w->timelineBar()->marks();
  ASSERT_EQ(marks.size(), 3u);  // policy, τ, Dt
  EXPECT_EQ(marks[2].k, 1000);
  EXPECT_EQ(marks[2].end_k, 1000 + 10000);  // 5 τ at h = 1e-4 s
  EXPECT_EQ(marks[2].text.toStdString(), "Dt 2 → 200 (filter τ = 0.2 s)");
  EXPECT_EQ(marks[0].end_k, marks[0].k);  // the policy itself is instant
  // Back to instant: the spin box is off, and the record says instant.
  p->livePolicy()->setCurrentIndex(0);
  settle(*w);
  EXPECT_EQ(w->runner().scenario().live.policy, LivePolicy::kInstant);
  EXPECT_FALSE(p->liveValue()->isEnabled());
}

}  // namespace
}  // namespace implab::ui
