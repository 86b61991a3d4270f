// Scenarios: the paper's values, the JSON format, and the errors for every class of bad input.
#include "implab/scenario.h"

#include <gtest/gtest.h>

#include <cmath>

#include "implab/computed_torque.h"
#include "implab/scenario_io.h"

namespace implab {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Scenario, DefaultsAreThePapersValues) {
  const Scenario sc;
  EXPECT_EQ(sc.arm.l1, 0.16);
  EXPECT_EQ(sc.arm.m2, 1.0);
  EXPECT_EQ(sc.control.kp, 4000.0);
  EXPECT_EQ(sc.control.kv, 2000.0);
  EXPECT_EQ(sc.impedance.mt, Eigen::Vector2d(2, 2));
  EXPECT_EQ(sc.impedance.dt, Eigen::Vector2d(2, 2));
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(90, 90));
  EXPECT_EQ(sc.wall.ke, 2000.0);
  EXPECT_EQ(sc.wall.be, 0.1);
  EXPECT_EQ(sc.sim.step, 1e-4);
  EXPECT_NO_THROW(validate(sc));
}

TEST(Scenario, PaperFileEqualsTheDefaults) {
  Scenario file = builtinScenario("paper");
  file.description.clear();  // the only thing a file adds to the defaults
  EXPECT_EQ(scenarioToJson(file), scenarioToJson(Scenario{})) << scenarioToText(file);
}

TEST(Scenario, BuiltinVariantsDifferOnlyWhereNamed) {
  EXPECT_FALSE(builtinScenario("paper-no-impedance").impedance.enabled);
  EXPECT_TRUE(builtinScenario("paper-no-impedance").wall.enabled);
  EXPECT_FALSE(builtinScenario("paper-no-wall").wall.enabled);
  for (const auto& b : builtinScenarios()) EXPECT_NO_THROW(builtinScenario(b.name)) << b.name;
}

TEST(Scenario, TextRoundTripIsExact) {
  Scenario sc;
  sc.impedance.kt = Eigen::Vector2d(50, 75.5);
  sc.wall.normal_deg = 170.25;
  sc.trajectory.kind = TrajectoryKind::kWaypoints;
  sc.trajectory.points = {{0.1, 0.1}, {0.2, 0.0}, {0.1, -0.1}};
  sc.trajectory.speed = 0.1;
  sc.trajectory.blend = 0.2;
  const Scenario back = parseScenario(scenarioToText(sc), "test");
  EXPECT_EQ(scenarioToJson(back), scenarioToJson(sc));
}

TEST(Scenario, DottedAndNestedKeysMeanTheSame) {
  const Scenario a = parseScenario(R"({"impedance": {"kt": 50}, "wall.x": 0.22})", "a");
  const Scenario b = parseScenario(R"({"impedance.kt": 50, "wall": {"x": 0.22}})", "b");
  EXPECT_EQ(scenarioToJson(a), scenarioToJson(b));
  EXPECT_EQ(a.impedance.kt, Eigen::Vector2d(50, 50));
}

TEST(Scenario, UnknownKeyIsAnErrorWithASuggestion) {
  const std::string msg = errorOf([] { parseScenario(R"({"impedance": {"kk": 5}})", "f.json"); });
  EXPECT_TRUE(contains(msg, "f.json")) << msg;
  EXPECT_TRUE(contains(msg, "unknown key 'impedance.kk'")) << msg;
  EXPECT_TRUE(contains(msg, "did you mean 'impedance.kt'")) << msg;
  // Case does not count: Impedance.Kt is two edits from impedance.mt too, but it means kt.
  const std::string cased = errorOf([] { parseScenario(R"({"Impedance.Kt": 5})", "f.json"); });
  EXPECT_TRUE(contains(cased, "did you mean 'impedance.kt'")) << cased;
}

TEST(Scenario, OutOfRangeNamesFieldValueAndRange) {
  Scenario sc;
  const std::string msg = errorOf([&] { setParameter(sc, "impedance.mt", -1.0); });
  EXPECT_TRUE(contains(msg, "impedance.mt = -1")) << msg;
  EXPECT_TRUE(contains(msg, "allowed 0.001 to 10000 kg")) << msg;
  EXPECT_EQ(sc.impedance.mt, Eigen::Vector2d(2, 2));  // unchanged
}

TEST(Scenario, WrongTypesAreRefused) {
  Scenario sc;
  EXPECT_TRUE(contains(errorOf([&] { setParameter(sc, "wall.ke", "stiff"); }), "not a number"));
  EXPECT_TRUE(contains(errorOf([&] { setParameter(sc, "wall.enabled", 3); }), "not a boolean"));
  // A word that is not one of the two accepted (on, off) names both ways to say it.
  EXPECT_TRUE(contains(errorOf([&] { setParameter(sc, "wall.enabled", "yes"); }),
                       "use true or false (or \"on\", \"off\")"));
  setParameter(sc, "wall.enabled", "off");
  EXPECT_FALSE(sc.wall.enabled);
  setParameter(sc, "wall.enabled", "on");
  EXPECT_TRUE(sc.wall.enabled);
  EXPECT_TRUE(
      contains(errorOf([&] { setParameter(sc, "sim.plant", "mujoco"); }), "one of analytic,box2d"));
  EXPECT_TRUE(contains(errorOf([&] {
                         setParameter(sc, "impedance.kt", nlohmann::json::array({1, 2, 3}));
                       }),
                       "[x, y]"));
  EXPECT_TRUE(contains(
      errorOf([&] { setParameter(sc, "trajectory.points", nlohmann::json::parse("[[1]]")); }),
      "[x, y]"));
  const std::string before = scenarioToText(sc);
  EXPECT_EQ(scenarioToText(sc), before);
}

TEST(Scenario, NonFiniteNumbersAreRefused) {
  Scenario sc;
  sc.wall.ke = std::nan("");
  EXPECT_TRUE(contains(errorOf([&] { validate(sc); }), "wall.ke"));
}

TEST(Scenario, UnstableInnerLoopIsRefused) {
  Scenario sc;
  sc.sim.step = 1e-3;  // MODEL.md: exactly marginal with the paper's gains, so refused
  const std::string msg = errorOf([&] { validate(sc); });
  EXPECT_TRUE(contains(msg, "sim.step = 0.001")) << msg;
  EXPECT_TRUE(contains(msg, "unstable")) << msg;
  sc.sim.step = 9e-4;
  EXPECT_NO_THROW(validate(sc));
}

TEST(Scenario, OverrideParsesJsonOrWords) {
  Scenario sc;
  applyOverride(sc, "impedance.kt=[10,20]");
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(10, 20));
  applyOverride(sc, "wall.enabled=off");
  EXPECT_FALSE(sc.wall.enabled);
  applyOverride(sc, "trajectory.type=circle");
  EXPECT_EQ(sc.trajectory.kind, TrajectoryKind::kCircle);
  EXPECT_TRUE(contains(errorOf([&] { applyOverride(sc, "impedance.kt"); }), "not KEY=VALUE"));
  EXPECT_TRUE(contains(errorOf([&] { applyOverride(sc, "=5"); }), "not KEY=VALUE"));
}

// The decimals JSON refuses but the other options take (--duration .5): numbers here too, in a list
// as well; hexadecimal is not read as a number.
TEST(Scenario, OverrideTakesTheDecimalsPeopleType) {
  Scenario sc;
  applyOverride(sc, "impedance.kt=.5");
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(0.5, 0.5));
  applyOverride(sc, "impedance.kt=5.");
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(5, 5));
  applyOverride(sc, "impedance.kt=+5");
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(5, 5));
  applyOverride(sc, "impedance.kt=[.25, 2.5e1]");
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(0.25, 25));
  const std::string msg = errorOf([&] { applyOverride(sc, "impedance.kt=0x10"); });
  EXPECT_TRUE(contains(msg, "impedance.kt = \"0x10\" is not a number")) << msg;
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(0.25, 25));
}

// nan and inf are numbers in a list too, so the refusal shows the list as typed and says that a
// number is out of range, not that the list is no number.
TEST(Scenario, OverrideTakesNanAndInfInsideAList) {
  Scenario sc;
  const Scenario before = sc;
  std::string msg = errorOf([&] { applyOverride(sc, "impedance.kt=[1,nan]"); });
  EXPECT_TRUE(contains(msg, "impedance.kt = [1, nan] is out of range")) << msg;
  msg = errorOf([&] { applyOverride(sc, "impedance.kt=[ -Inf , 5]"); });
  EXPECT_TRUE(contains(msg, "impedance.kt = [-inf, 5] is out of range")) << msg;
  msg = errorOf([&] { applyOverride(sc, "trajectory.points=[[0.1,0],[0.2,nan]]"); });
  EXPECT_TRUE(contains(msg, "[[0.1, 0], [0.2, nan]]")) << msg;
  msg = errorOf([&] { applyOverride(sc, "impedance.kt=[1,abc]"); });
  EXPECT_TRUE(contains(msg, "not a number")) << msg;
  // A list that is not one stays the text typed: an empty element, unbalanced brackets.
  msg = errorOf([&] { applyOverride(sc, "impedance.kt=[1,]"); });
  EXPECT_TRUE(contains(msg, "impedance.kt = \"[1,]\" is not a number")) << msg;
  msg = errorOf([&] { applyOverride(sc, "impedance.kt=[1],[2]"); });
  EXPECT_TRUE(contains(msg, "impedance.kt = \"[1],[2]\" is not a number")) << msg;
  // A comma inside quotes is not a separator.
  msg = errorOf([&] { applyOverride(sc, "impedance.kt=[\"a,b\", nan]"); });
  EXPECT_TRUE(contains(msg, "impedance.kt = [\"a,b\", nan]")) << msg;
  EXPECT_EQ(scenarioToText(sc), scenarioToText(before));  // nothing changed
  applyOverride(sc, "impedance.kt=[ 30 , 60 ]");          // JSON as it was
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(30, 60));
}

TEST(Scenario, RigidWallNeedsTheBox2DPlant) {
  Scenario sc;
  sc.wall.rigid = true;
  EXPECT_TRUE(contains(errorOf([&] { validate(sc); }), "wall.rigid"));
}

TEST(Scenario, MalformedJsonNamesTheOrigin) {
  const std::string msg = errorOf([] { parseScenario("{ \"wall\": ", "broken.json"); });
  EXPECT_TRUE(contains(msg, "broken.json: not valid JSON")) << msg;
  EXPECT_TRUE(contains(errorOf([] { parseScenario("[1, 2]", "x"); }), "JSON object"));
}

// A key given twice would silently take the last value: refused, in one object, nested and dotted,
// or in a record's scenario; the same key in two objects is two keys.
TEST(Scenario, AKeyGivenTwiceIsRefused) {
  const std::string twice = errorOf(
      [] { parseScenario(R"({"impedance": {"kt": 45}, "impedance": {"kt": 30}})", "t.json"); });
  EXPECT_TRUE(contains(twice, "t.json: impedance is given twice in one object")) << twice;
  EXPECT_TRUE(
      contains(errorOf([] { parseScenario(R"({"impedance": {"kt": 45, "kt": 30}})", "t.json"); }),
               "t.json: impedance.kt is given twice"));
  // Named by its path, through lists: the second kept run's "set" has impedance.kt twice.
  try {
    parseScenario(R"({"kept_runs": [{"name": "a", "set": {"wall.ke": 1}},
                                    {"name": "b", "set": {"impedance.kt": 1, "impedance.kt": 2}}],
                      "trajectory": {"points": [[0.1, 0], [0.2, 0]]}})",
                  "t.json");
    ADD_FAILURE() << "not refused";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "kept_runs[1].set.impedance.kt");
    EXPECT_TRUE(contains(e.what(), "t.json: kept_runs[1].set.impedance.kt is given twice"))
        << e.what();
  }
  const std::string both =
      errorOf([] { parseScenario(R"({"impedance": {"kt": 45}, "impedance.kt": 30})", "t.json"); });
  EXPECT_TRUE(contains(both, "impedance.kt is given twice")) << both;
  const Scenario ok = parseScenario(R"({"impedance": {"kt": 45}, "wall": {"ke": 500}, "kept_runs": [
                       {"name": "a", "set": {"impedance.kt": 1}},
                       {"name": "b", "set": {"impedance.kt": 2}}]})",
                                    "t.json");
  EXPECT_EQ(ok.impedance.kt(0), 45.0);
}

// Regressions from fuzzing (tests/fuzz): each once escaped as an uncaught exception.
TEST(Scenario, FuzzFoundNumberBeyondDoubleIsRefused) {
  const std::string msg = errorOf([] { parseScenario("66666e66666 \xcctraj-6}},*\"", "fuzz"); });
  EXPECT_TRUE(contains(msg, "not valid JSON")) << msg;
  EXPECT_TRUE(contains(errorOf([] { parseScenario(R"({"wall": {"ke": 1e400}})", "f"); }),
                       "not valid JSON"));
  Scenario sc;
  // On the command line 1e400 is the infinity it rounds to: out of range, as inf is.
  EXPECT_TRUE(contains(errorOf([&] { applyOverride(sc, "wall.ke=1e400"); }),
                       "wall.ke = inf is out of range"));
  EXPECT_TRUE(contains(errorOf([&] { applyOverride(sc, "wall.ke=-1e999"); }),
                       "wall.ke = -inf is out of range"));
}

TEST(Scenario, FuzzFoundInvalidUtf8InAValueIsRefused) {
  Scenario sc;
  const std::string msg = errorOf([&] { applyOverride(sc, "sim.plant=bo\xff\xffx2d"); });
  EXPECT_TRUE(contains(msg, "sim.plant = ")) << msg;
  EXPECT_TRUE(contains(msg, "one of analytic,box2d")) << msg;
  EXPECT_EQ(sc.sim.plant, PlantKind::kAnalytic);
}

TEST(Scenario, EveryKeyIsListedWithUnitAndRange) {
  for (const ParamKey& k : parameterKeys()) {
    EXPECT_FALSE(describeRange(k).empty()) << k.key;
    EXPECT_NE(findParameterKey(k.key), nullptr);
    EXPECT_NO_THROW(getParameter(Scenario{}, k)) << k.key;
  }
  for (const char* key : {"arm.l1",       "arm.l2",       "arm.m1",          "arm.m2",
                          "arm.g",        "control.kp",   "control.kv",      "impedance.enabled",
                          "impedance.mt", "impedance.dt", "impedance.kt",    "wall.enabled",
                          "wall.x",       "wall.y",       "wall.normal_deg", "wall.ke",
                          "wall.be",      "sim.step",     "sim.duration",    "sim.plant"})
    EXPECT_NE(findParameterKey(key), nullptr) << key;
}

// live.policy, live.rate, live.tau: instant by default and in every built-in scenario; saved and
// read back; bad values refused with the key, the value and what is allowed, changing nothing.
TEST(Scenario, LivePolicyKeysDefaultRoundTripAndRefusals) {
  for (const auto& b : builtinScenarios())
    EXPECT_EQ(builtinScenario(b.name).live.policy, LivePolicy::kInstant) << b.name;
  Scenario sc;
  applyOverride(sc, "live.policy=filter");
  applyOverride(sc, "live.tau=0.2");
  applyOverride(sc, "live.rate=50");
  EXPECT_EQ(sc.live.policy, LivePolicy::kFilter);
  const Scenario back = parseScenario(scenarioToText(sc), "text");
  EXPECT_EQ(back.live.policy, LivePolicy::kFilter);
  EXPECT_EQ(back.live.tau, 0.2);
  EXPECT_EQ(back.live.rate, 50.0);
  EXPECT_TRUE(contains(scenarioToText(sc), "\"policy\": \"filter\""));

  const Scenario before = sc;
  std::string msg = errorOf([&] { applyOverride(sc, "live.rate=0"); });
  EXPECT_TRUE(contains(msg, "live.rate = 0 is out of range")) << msg;
  EXPECT_TRUE(contains(msg, "units/s")) << msg;
  msg = errorOf([&] { applyOverride(sc, "live.rate=-3"); });
  EXPECT_TRUE(contains(msg, "live.rate = -3")) << msg;
  msg = errorOf([&] { applyOverride(sc, "live.tau=0"); });
  EXPECT_TRUE(contains(msg, "live.tau = 0 is out of range")) << msg;
  EXPECT_TRUE(contains(msg, " s")) << msg;
  msg = errorOf([&] { applyOverride(sc, "live.policy=gentle"); });
  EXPECT_TRUE(contains(msg, "live.policy = \"gentle\"")) << msg;
  EXPECT_TRUE(contains(msg, "one of instant,slew,filter")) << msg;
  msg = errorOf([&] { parseScenario(R"({"live": {"tau": -1}})", "f.json"); });
  EXPECT_TRUE(contains(msg, "f.json: live.tau = -1")) << msg;
  EXPECT_EQ(sc.live, before.live);  // nothing changed
}

}  // namespace
}  // namespace implab

namespace implab {
namespace {

// A refused value is shown as the user would write it: nan and inf by name (JSON would say null),
// decimals in their shortest form.
TEST(ScenarioErrors, ShowTheValueAsTyped) {
  Scenario sc = builtinScenario("paper");
  const Scenario before = sc;
  auto message = [&](const nlohmann::json& v) {
    try {
      setParameter(sc, "sim.duration", v);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(std::nan("")).find("sim.duration = nan is out of range"), std::string::npos)
      << message(std::nan(""));
  EXPECT_NE(message(HUGE_VAL).find("sim.duration = inf is out of range"), std::string::npos);
  EXPECT_NE(message(-HUGE_VAL).find("sim.duration = -inf is out of range"), std::string::npos);
  EXPECT_NE(message(-1.5).find("sim.duration = -1.5 is out of range"), std::string::npos);
  EXPECT_NE(message(-1.0).find("sim.duration = -1 is out of range"), std::string::npos)
      << message(-1.0);  // not -1.0
  EXPECT_NE(message(1e9).find("sim.duration = 1e+09 is out of range"), std::string::npos)
      << message(1e9);
  EXPECT_EQ(scenarioToText(sc), scenarioToText(before));  // nothing changed
}

// An unstable sampled inner loop is refused with the advice that can help. MODEL.md's A has
// det A = 1 − Kv h + Kp h²/2 and trace 2 − Kv h − Kp h²/2, so by Jury's test ρ(A) < 1 exactly when
// Kp > 0 and Kp h/2 < Kv < 2/h (a window while Kp h² < 4); each case is checked against ρ itself.
TEST(Scenario, AnUnstableInnerLoopIsRefusedWithAdviceThatHelps) {
  const auto rho = [](const Scenario& s) {
    return innerLoopSpectralRadius(s.control.kp, s.control.kv, s.sim.step);
  };
  Scenario sc;
  sc.control.kv = 0.0;
  sc.control.kp = 1e8;  // h = 1e-4 s: Kp h² = 1, the window is 5000 < Kv < 20000
  std::string msg = errorOf([&] { validate(sc); });
  EXPECT_TRUE(contains(msg, "control.kv must lie between Kp*h/2 = 5000 and 2/h = 20000 1/s"))
      << msg;
  EXPECT_FALSE(contains(msg, "reduce sim.step")) << msg;  // with Kv = 0 no step helps
  sc.control.kv = 5001.0;
  EXPECT_LT(rho(sc), 1.0);  // inside the window
  sc.control.kv = 4999.0;
  EXPECT_GE(rho(sc), 1.0);
  msg = errorOf([&] { validate(sc); });
  EXPECT_TRUE(contains(msg, "or reduce sim.step below 2*Kv/Kp = 9.998e-05 s")) << msg;
  sc.sim.step = 9.99e-5;
  EXPECT_LT(rho(sc), 1.0);  // the smaller step it names does help
  sc = Scenario{};
  sc.control.kp = 0.0;
  msg = errorOf([&] { validate(sc); });
  EXPECT_TRUE(contains(msg, "control.kp must be above 0")) << msg;
  sc = Scenario{};
  sc.control.kp = 1e8;
  sc.sim.step = 1e-3;  // Kp h² = 100: no Kv works
  msg = errorOf([&] { validate(sc); });
  EXPECT_TRUE(contains(msg, "reduce sim.step below 2/sqrt(Kp) = 2e-04 s")) << msg;
  sc = Scenario{};
  sc.sim.step = 1e-3;  // the paper's gains: Kv h = 2, ρ = 1
  msg = errorOf([&] { validate(sc); });
  EXPECT_TRUE(contains(msg,
                       "between Kp*h/2 = 2 and 2/h = 2000 1/s at this step, or reduce "
                       "sim.step below 2/Kv = 0.001 s"))
      << msg;
  sc.control.kv = 1500.0;
  EXPECT_NO_THROW(validate(sc));
}

}  // namespace
}  // namespace implab
