// The "Live changes" control: the policy and its number reach the simulation through the panel's
// one apply path (as events), and the timeline bar draws a ramp's extent and describes it.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QDoubleSpinBox>

#include "implab/event.h"
#include "implab/scenario_io.h"
#include "implab/sim_runner.h"
#include "implab/simulator.h"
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

// A change made while an earlier one still ramps travels from the value in force, and the
// timeline's band says so: Kt 90 → 190 at 0.1 s under slew at 100 N/m per s, then → 200 at 0.11 s,
// when 91 N/m is in force. The band must end where the Simulator's Kt arrives, (200 − 91) / 100 =
// 1.09 s after the second change (measured from the first change's target it would say 0.1 s).
TEST(TimelineBar, ARampRetargetedMidwayEndsWhereTheSimulatorsValueArrives) {
  Timeline tl;
  tl.initial = builtinScenario("paper");
  tl.initial.live.policy = LivePolicy::kSlew;
  tl.initial.live.rate = 100.0;
  tl.step = tl.initial.sim.step;
  Event a = Event::assign({{"impedance.kt", 190.0}});
  a.step = 1000;
  Event b = Event::assign({{"impedance.kt", 200.0}});
  b.step = 1100;
  // Changes of other keys while Kt travels have no band of their own: Dt to the value it has,
  // the run's duration, an unknown key (refused).
  Event c = Event::assign({{"impedance.dt", 2.0}});
  c.step = 1200;
  Event d = Event::assign({{"sim.duration", 20.0}});
  d.step = 1300;
  Event bad = Event::assign({{"impedance.nope", 1.0}});
  bad.step = 1400;
  tl.events = {a, b, c, d, bad};
  const std::vector<TimelineBar::Mark> marks = TimelineBar::marksOf(tl);
  ASSERT_EQ(marks.size(), 5u);
  EXPECT_EQ(marks[0].end_k, 1000 + 10000);  // 100 N/m at 100 N/m per s
  for (size_t i = 2; i < 5; ++i) EXPECT_EQ(marks[i].end_k, marks[i].k) << i;
  // The Simulator with the same events: the first step with Kt = 200 in force.
  Simulator sim(tl.initial);
  long arrived = -1;
  for (long k = 0; k < 20000 && arrived < 0; ++k) {
    if (k == a.step) applyEvent(sim, a);
    if (k == b.step) applyEvent(sim, b);
    if (sim.applied().impedance.kt(0) == 200.0) arrived = k;
    sim.step();
  }
  ASSERT_GT(arrived, 0);
  EXPECT_NEAR(double(arrived), 1100 + 10900, 1.0);  // the closed form above
  EXPECT_NEAR(double(marks[1].end_k), double(arrived), 1.0);
}

}  // namespace
}  // namespace implab::ui
