// Kept runs in a scenario file: what a valid list means, and that a malformed one is refused with
// the field named, whichever way the file is loaded.
#include "implab/kept_runs.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "implab/scenario_io.h"

namespace implab {
namespace {

nlohmann::json withKept(const nlohmann::json& kept) {
  nlohmann::json j = nlohmann::json::parse(scenarioToText(builtinScenario("paper")));
  j["kept_runs"] = kept;
  return j;
}

// The field a refusal names, or "" when the file is accepted.
std::string refusedField(const nlohmann::json& kept) {
  try {
    scenarioFromJson(withKept(kept));
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("kept_runs"), std::string::npos) << e.what();
    return e.field();
  }
  return "";
}

TEST(KeptRuns, SetAssignsOverTheFilesScenario) {
  const Scenario base = builtinScenario("paper");
  const auto runs = keptRunsFromJson(nlohmann::json::parse(R"([
      {"name": "soft", "set": {"impedance.kt": 45, "sim.duration": 0.5}},
      {"name": "same"}])"),
                                     base);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].name, "soft");
  Scenario expect = base;
  expect.impedance.kt = Eigen::Vector2d(45, 45);
  expect.sim.duration = 0.5;
  EXPECT_EQ(scenarioToText(runs[0].experiment.scenario), scenarioToText(expect));
  EXPECT_EQ(scenarioToText(runs[1].experiment.scenario), scenarioToText(base));
  EXPECT_TRUE(runs[0].experiment.events.empty());
}

TEST(KeptRuns, WrittenEntryReadsBackToTheSameExperiment) {
  const Scenario base = builtinScenario("paper");
  KeptRunSpec run{"Kt=45", {base, {}}};
  run.experiment.scenario.impedance.kt = Eigen::Vector2d(45, 90);
  run.experiment.scenario.sim.duration = 2.0;
  Event e = Event::assign({{"impedance.dt", 20.0}});
  e.step = 5000;
  run.experiment.events.push_back(e);
  const nlohmann::ordered_json j = keptRunToJson(run, base);
  EXPECT_EQ(j["set"].size(), 2u);  // Kt and the duration, nothing else
  const auto back =
      keptRunsFromJson(nlohmann::json::array({nlohmann::json::parse(j.dump())}), base);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "Kt=45");
  EXPECT_EQ(scenarioToText(back[0].experiment.scenario), scenarioToText(run.experiment.scenario));
  ASSERT_EQ(back[0].experiment.events.size(), 1u);
  EXPECT_EQ(back[0].experiment.events[0].step, 5000);
  EXPECT_EQ(eventsToJson(back[0].experiment.events).dump(),
            eventsToJson(run.experiment.events).dump());
}

TEST(KeptRuns, MalformedListsAreRefusedNamingTheField) {
  using nlohmann::json;
  EXPECT_EQ(refusedField(json::parse(R"({"name": "a"})")), "kept_runs");
  EXPECT_EQ(refusedField(json::parse(R"([5])")), "kept_runs[0]");
  EXPECT_EQ(refusedField(json::parse(R"([{"set": {}}])")), "kept_runs[0].name");
  EXPECT_EQ(refusedField(json::parse(R"([{"name": 3}])")), "kept_runs[0].name");
  EXPECT_EQ(refusedField(json::parse(R"([{"name": "a"}, {"name": "b", "colour": 1}])")),
            "kept_runs[1].colour");
  EXPECT_EQ(refusedField(json::parse(R"([{"name": "a", "set": [1]}])")), "kept_runs[0].set");
  EXPECT_EQ(refusedField(json::parse(R"([{"name": "a", "set": {"impedance.kk": 1}}])")),
            "kept_runs[0].set.impedance.kk");
  EXPECT_EQ(refusedField(json::parse(R"([{"name": "a", "set": {"wall.ke": -5}}])")),
            "kept_runs[0].set.wall.ke");
  EXPECT_EQ(refusedField(json::parse(R"([{"name": "a", "events": [{"t": 1e9, "reset": true}]}])")),
            "kept_runs[0].events[0].t");
  EXPECT_EQ(refusedField(json::parse(R"([{"name": "a", "set": {"impedance.kt": 45}}])")), "");
}

TEST(KeptRuns, RefusalSaysWhatIsAllowed) {
  try {
    scenarioFromJson(withKept(nlohmann::json::parse(R"([{"name": "a", "set": {"wall.ke": -5}}])")));
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("kept_runs[0].set"), std::string::npos) << m;
    EXPECT_NE(m.find("-5"), std::string::npos) << m;
  }
}

// One read gives the file's experiment (events scheduled) and its kept runs; a built-in name and a
// run's record have none; a malformed entry is refused with the file's path.
TEST(KeptRuns, AScenarioFileLoadsItsExperimentAndItsRunsTogether) {
  const std::string path = ::testing::TempDir() + "kept_runs_file.json";
  nlohmann::json j =
      withKept(nlohmann::json::parse(R"([{"name": "soft", "set": {"impedance.kt": 45}}])"));
  j["events"] = nlohmann::json::parse(R"([{"t": 1.5, "set": {"impedance.dt": 20}}])");
  { std::ofstream(path) << j.dump(); }
  const ExperimentFile file = loadExperimentFile(path);
  ASSERT_EQ(file.experiment.events.size(), 1u);
  EXPECT_EQ(file.experiment.events[0].step, 15000);  // 1.5 s of 1e-4 s steps
  EXPECT_EQ(scenarioToText(file.experiment.scenario), scenarioToText(builtinScenario("paper")));
  ASSERT_EQ(file.kept.size(), 1u);
  EXPECT_EQ(file.kept[0].name, "soft");
  EXPECT_EQ(file.kept[0].experiment.scenario.impedance.kt, Eigen::Vector2d(45, 45));

  EXPECT_TRUE(loadExperimentFile("paper").kept.empty());

  j["kept_runs"] = nlohmann::json::parse(R"([{"name": "bad", "set": {"impedance.kt": -1}}])");
  { std::ofstream(path) << j.dump(); }
  try {
    loadExperimentFile(path);
    ADD_FAILURE() << "a kept run with Kt = -1 was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("kept_runs[0]"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace implab
