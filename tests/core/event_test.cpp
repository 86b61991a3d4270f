// Events: parsing and every refusal, the JSON round trip, and the replay identity: runToEnd with
// events gives exactly the bytes of the same changes applied by hand with Simulator::setScenario
// (and setPerturbation, reset) at those steps.
#include "implab/event.h"

#include <gtest/gtest.h>

#include <string>

#include "implab/run.h"
#include "implab/run_log.h"
#include "test_support.h"

namespace implab {
namespace {

Scenario shortPaper(double duration = 7.0) {
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = duration;
  return sc;
}

std::vector<Event> parse(const std::string& text, const Scenario& sc = shortPaper()) {
  return eventsFromJson(nlohmann::json::parse(text), sc);
}

// The refusal's message mentions `needle` (the field, the value or the range).
void expectRefused(const std::string& text, const std::string& needle) {
  try {
    parse(text);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message: " << e.what() << "\nfor: " << text;
  }
}

// A record's "step" counts steps of its own sim.step: replayed at another step, the event keeps its
// time (step 60000 of 1e-4 s is t = 6 s: step 120000 of 5e-5 s, 20000 of 3e-4 s), and a time that
// is not on the new grid is refused, naming the event, the file's step and the time.
TEST(Events, StepIndicesKeepTheirTimeOnAnotherStep) {
  const nlohmann::json events =
      nlohmann::json::parse(R"([{"step": 60000, "set": {"impedance.dt": 200}}])");
  Scenario finer = shortPaper();
  finer.sim.step = 5e-5;
  EXPECT_EQ(eventsFromJson(events, finer, 1e-4).at(0).step, 120000);
  Scenario coarser = shortPaper();
  coarser.sim.step = 2e-4;
  EXPECT_EQ(eventsFromJson(events, coarser, 1e-4).at(0).step, 30000);
  EXPECT_EQ(eventsFromJson(events, shortPaper(), 1e-4).at(0).step, 60000);  // the same step
  EXPECT_EQ(eventsFromJson(events, finer).at(0).step, 60000);  // no file step: its own grid
  try {
    eventsFromJson(nlohmann::json::parse(R"([{"step": 60001, "reset": true}])"), coarser, 1e-4);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("events[0].step = 60001 counts steps of the file's sim.step = 0.0001 s: "
                     "t = 6.0001 s"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("sim.step = 0.0002 s"), std::string::npos) << m;
  }
  // Half a step off the grid is refused however large the index (a relative tolerance let
  // 4999999999 steps of 2e-4 s through at 4e-4 s), and an index beyond the run names the time.
  Scenario long_run = shortPaper(1e6);
  long_run.sim.step = 4e-4;
  EXPECT_THROW(eventsFromJson(nlohmann::json::parse(R"([{"step": 4999999999, "reset": true}])"),
                              long_run, 2e-4),
               ScenarioError);
  EXPECT_EQ(eventsFromJson(nlohmann::json::parse(R"([{"step": 4999999998, "reset": true}])"),
                           long_run, 2e-4)
                .at(0)
                .step,
            2499999999);
  try {
    eventsFromJson(nlohmann::json::parse(R"([{"step": 90000, "reset": true}])"), finer, 1e-4);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("t = 9 s, which is outside the run"), std::string::npos)
        << e.what();
  }
}

TEST(Events, ParsesTheIssuesExampleAndRoundsTimeToTheNearestStep) {
  const auto ev = parse(R"([{"t": 5.0, "set": {"impedance.kt": 45, "impedance.dt": 20}},
                            {"t": 6.00004, "set": {"wall.x": 0.21}},
                            {"step": 12000, "perturbation": {"anchor": [0.2, -0.1], "on": true}},
                            {"t": 1.23456, "reset": true}])");
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_EQ(ev[0].step, 12000);  // sorted by step
  EXPECT_EQ(ev[0].kind, Event::Kind::kPerturbation);
  EXPECT_EQ(ev[0].anchor, Eigen::Vector2d(0.2, -0.1));
  EXPECT_TRUE(ev[0].on);
  EXPECT_EQ(ev[1].step, 12346);  // 1.23456 / 1e-4 = 12345.6 → 12346
  EXPECT_EQ(ev[1].kind, Event::Kind::kReset);
  EXPECT_EQ(ev[2].step, 50000);
  ASSERT_EQ(ev[2].set.size(), 2u);  // applied together: their order does not matter
  EXPECT_EQ(applySet(shortPaper(), ev[2]).impedance.kt, Eigen::Vector2d(45, 45));
  EXPECT_EQ(applySet(shortPaper(), ev[2]).impedance.dt, Eigen::Vector2d(20, 20));
  EXPECT_EQ(ev[3].step, 60000);  // 6.00004 s is 60000.4 steps
}

TEST(Events, SameStepEventsKeepTheirOrder) {
  const auto ev = parse(R"([{"step": 10, "set": {"impedance.kt": 45}},
                            {"step": 5, "set": {"impedance.kt": 30}},
                            {"step": 10, "set": {"impedance.kt": 60}}])");
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].set[0].second, 30);
  EXPECT_EQ(ev[1].set[0].second, 45);
  EXPECT_EQ(ev[2].set[0].second, 60);
}

TEST(Events, SectionFormInsideSetIsAccepted) {
  const auto ev = parse(R"([{"t": 1, "set": {"impedance": {"kt": 45}}}])");
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].set[0].first, "impedance.kt");
}

TEST(Events, EveryRefusalNamesTheFieldAndWhatIsAllowed) {
  expectRefused(R"({"t": 1})", "must be a list");
  expectRefused(R"([3])", "events[0]");
  expectRefused(R"([{"set": {"impedance.kt": 45}}])", "\"t\" (seconds) or \"step\"");
  expectRefused(R"([{"t": 1, "step": 10, "set": {"impedance.kt": 45}}])", "one of them");
  expectRefused(R"([{"t": "soon", "set": {"impedance.kt": 45}}])", "events[0].t");
  expectRefused(R"([{"t": -0.5, "set": {"impedance.kt": 45}}])", "allowed 0 to sim.duration = 7");
  expectRefused(R"([{"t": 7.5, "set": {"impedance.kt": 45}}])",
                "events[0].t = 7.5 s is outside the run");
  expectRefused(R"([{"step": 1.5, "set": {"impedance.kt": 45}}])", "whole step index");
  expectRefused(R"([{"step": 70001, "set": {"impedance.kt": 45}}])", "allowed 0 to 70000");
  expectRefused(R"([{"step": -1, "set": {"impedance.kt": 45}}])", "events[0].step");
  expectRefused(R"([{"t": 1}])", "exactly one of");
  expectRefused(R"([{"t": 1, "set": {"impedance.kt": 45}, "reset": true}])", "exactly one of");
  expectRefused(R"([{"t": 1, "when": 2, "reset": true}])", "events[0].when");
  expectRefused(R"([{"t": 1, "set": {}}])", "events[0].set");
  expectRefused(R"([{"t": 1, "set": 45}])", "events[0].set");
  expectRefused(R"([{"t": 1, "set": {"impedance.kq": 45}}])",
                "events[0].set.impedance.kq is not a parameter key (did you mean 'impedance.kt'?");
  expectRefused(R"([{"t": 1, "set": {"sim.step": 1e-5}}])", "cannot change during a run");
  expectRefused(R"([{"t": 1, "set": {"sim.duration": 20}}])", "cannot change during a run");
  expectRefused(R"([{"t": 1, "set": {"impedance.kt": -4}}])", "impedance.kt");
  expectRefused(R"([{"t": 1, "set": {"impedance.kt": "stiff"}}])", "is not a number");
  expectRefused(R"([{"t": 1, "set": {"control.kv": 1e5, "control.kp": 1e8}}])", "sim.step");
  expectRefused(R"([{"t": 1, "perturbation": {"anchor": [0.2, -0.1]}}])", "true or false");
  expectRefused(R"([{"t": 1, "perturbation": {"on": true}}])", "is needed");
  expectRefused(R"([{"t": 1, "perturbation": {"anchor": [0.2], "on": true}}])", "[x, y]");
  expectRefused(R"([{"t": 1, "perturbation": {"anchor": [20, 0], "on": true}}])", "-10 to 10 m");
  expectRefused(R"([{"t": 1, "perturbation": {"anchor": [0, 0], "on": true, "k": 3}}])",
                "perturbation.k");
  expectRefused(R"([{"t": 1, "perturbation": true}])", "must be an object");
  expectRefused(R"([{"t": 1, "reset": false}])", "must be true");
}

TEST(Events, RefusedFileRunsNothing) {
  // A scenario file's events go through the same checks, with the file's name in the message.
  nlohmann::json j = nlohmann::json::parse(R"({"sim": {"duration": 2},
      "events": [{"t": 3, "set": {"impedance.kt": 45}}]})");
  const ExperimentSource src = experimentSourceFromJson(j);
  EXPECT_THROW(eventsFromJson(src.events, src.scenario), ScenarioError);
}

TEST(Events, JsonRoundTripIsExact) {
  const auto ev = parse(R"([{"step": 3, "set": {"impedance.kt": 45.123456789012345,
                                                  "impedance.mt": [1, 3], "sim.plant": "box2d"}},
                            {"step": 7, "perturbation": {"anchor": [0.1, 0.3], "on": false}},
                            {"step": 9, "reset": true}])");
  const auto back = eventsFromJson(nlohmann::json::parse(eventsToJson(ev).dump()), shortPaper());
  ASSERT_EQ(back.size(), ev.size());
  for (size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(back[i].step, ev[i].step);
    EXPECT_EQ(back[i].kind, ev[i].kind);
    EXPECT_EQ(back[i].set, ev[i].set);
    EXPECT_EQ(back[i].anchor, ev[i].anchor);
    EXPECT_EQ(back[i].on, ev[i].on);
  }
}

TEST(Events, DiffEventHoldsExactlyTheChangedKeys) {
  Scenario a = shortPaper(), b = a;
  b.impedance.kt = Eigen::Vector2d(45, 45);
  b.wall.x = 0.21;
  b.name = "renamed";  // not a parameter
  const Event e = diffEvent(a, b);
  ASSERT_EQ(e.set.size(), 2u);
  EXPECT_EQ(e.set[0].first, "impedance.kt");
  EXPECT_EQ(e.set[1].first, "wall.x");
  Scenario c = applySet(a, e);
  c.name = b.name;
  EXPECT_EQ(scenarioToText(c), scenarioToText(b));
  EXPECT_TRUE(diffEvent(a, a).set.empty());
}

// The replay identity. The same experiment twice: once as events through runToEnd, once by hand,
// stepping a Simulator and calling setScenario / setPerturbation / reset at the step boundaries
// (after the row of step k). The CSVs must be the same bytes.
TEST(Events, ReplayEqualsTheSameChangesAppliedByHand) {
  const Scenario sc = shortPaper(7.0);
  const auto events = parse(R"([{"t": 5.0, "set": {"impedance.kt": 45, "impedance.dt": 20}},
                                {"t": 5.5, "set": {"wall.x": 0.21}},
                                {"step": 58000, "perturbation": {"anchor": [0.2, -0.1], "on": true}},
                                {"step": 60005, "perturbation": {"anchor": [0.2, -0.1], "on": false}},
                                {"t": 6.5, "reset": true}])",
                            sc);
  std::string replay(csvHeader());
  {
    Simulator sim(sc);
    RunOptions opts;
    opts.events = &events;
    opts.on_row = [&](const Snapshot& s) { appendCsvRow(&replay, s); };
    const RunResult r = runToEnd(sim, opts);
    // Every one of the 70000 steps counts, across the reset; the clock is since the reset.
    EXPECT_EQ(r.steps, 70000);
    EXPECT_EQ(r.resets, 1);
    EXPECT_EQ(r.t_end, 0.5);
  }
  std::string by_hand(csvHeader());
  {
    Simulator sim(sc);
    appendCsvRow(&by_hand, sim.snapshot());
    for (long k = 1; k <= 70000; ++k) {
      sim.step();
      if (sim.snapshot().step % 10 == 0 || k == 70000) appendCsvRow(&by_hand, sim.snapshot());
      if (k == 50000) {
        Scenario next = sim.scenario();
        next.impedance.kt = Eigen::Vector2d(45, 45);
        next.impedance.dt = Eigen::Vector2d(20, 20);
        sim.setScenario(next);
      } else if (k == 55000) {
        Scenario next = sim.scenario();
        next.wall.x = 0.21;
        sim.setScenario(next);
      } else if (k == 58000 || k == 60005) {
        Perturbation p;
        p.active = k == 58000;
        p.anchor = Eigen::Vector2d(0.2, -0.1);
        sim.setPerturbation(p);
      } else if (k == 65000) {
        sim.reset();
        appendCsvRow(&by_hand, sim.snapshot());
      }
    }
  }
  EXPECT_EQ(replay.size(), by_hand.size());
  EXPECT_TRUE(replay == by_hand);
  // And the changes mattered: without the events the bytes differ.
  std::string plain(csvHeader());
  Simulator sim(sc);
  RunOptions opts;
  opts.on_row = [&](const Snapshot& s) { appendCsvRow(&plain, s); };
  runToEnd(sim, opts);
  EXPECT_NE(plain, replay);
}

TEST(Events, AResetAtTheStepOfADivergenceStartsTheRunOver) {
  // The desktop program's Reset after a divergence, then Paper values: the window records both at
  // the step where the run stopped. The replay must go on from the reset, not end diverged.
  Scenario wild = shortPaper(12.0);
  wild.impedance.mt = Eigen::Vector2d(0.001, 0.001);
  wild.wall.ke = 1e8;
  Simulator probe(wild);
  RunOptions plain;
  const RunResult diverged = runToEnd(probe, plain);
  ASSERT_TRUE(diverged.diverged) << "the test needs a run that diverges";
  const long kd = diverged.steps;  // the step that diverged
  const long after = 10000;        // 1 s after the reset
  Scenario sc = wild;
  sc.sim.duration = double(kd + after) * sc.sim.step;
  Event reset = Event::reset();
  reset.step = kd;
  Event paper = diffEvent(wild, shortPaper(12.0));
  paper.step = kd;
  const std::vector<Event> events = {reset, paper};
  Simulator sim(sc);
  RunOptions opts;
  opts.events = &events;
  Snapshot last;
  opts.on_row = [&](const Snapshot& s) { last = s; };
  const RunResult r = runToEnd(sim, opts);
  EXPECT_FALSE(r.diverged) << r.message;
  EXPECT_EQ(r.resets, 1);
  EXPECT_EQ(r.steps, kd + after);
  // From the reset on it is the paper run from rest: 1 s of it, the same bits.
  Simulator fresh(shortPaper(double(after) * 1e-4));
  Snapshot fresh_last;
  RunOptions f;
  f.on_row = [&](const Snapshot& s) { fresh_last = s; };
  const RunResult ref = runToEnd(fresh, f);
  EXPECT_EQ(r.t_end, ref.t_end);
  EXPECT_EQ(last.x, fresh_last.x);
  EXPECT_EQ(last.f, fresh_last.f);
  EXPECT_EQ(r.metrics.peak_force_n, ref.metrics.peak_force_n);
  EXPECT_EQ(r.metrics.max_tracking_error_m, ref.metrics.max_tracking_error_m);
}

TEST(Events, StepCountOfAWholeNumberOfStepsIsExact) {
  for (long k : {1L, 7L, 150000L, 1234567L, 36000000L})
    EXPECT_EQ(stepCount(static_cast<double>(k) * 1e-4, 1e-4), k) << k;
  EXPECT_EQ(stepCount(0.00015, 1e-4), 2);  // not a whole number: the last step ends past it
}

}  // namespace
}  // namespace implab
