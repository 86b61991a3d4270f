// The command line as a user runs it: exit codes, messages, files written or not, determinism.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "temp_dir_test.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

class Cli : public implab::test::TempDirTest {
 protected:
  Result run(const std::string& args) {
    const std::string out = (dir_ / "stdout").string(), err = (dir_ / "stderr").string();
    const std::string cmd = std::string(IMPLAB_CLI) + " " + args + " > " + out + " 2> " + err;
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(out), read(err)};
  }
  bool nothingWritten() const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n != "stdout" && n != "stderr") return false;
    }
    return true;
  }
};

TEST_F(Cli, PaperRunWritesCsvJsonAndSummary) {
  const Result r = run("run --scenario paper --csv " + path("out.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read(path("out.csv"));
  EXPECT_EQ(csv.rfind("t,x,y,xd,yd,xr,yr,fx,fy,q1,q2,dq1,dq2,u1,u2", 0), 0u);
  // 15 s at one row per millisecond, t = 0 and t = 15 included, plus the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 15001 + 1);
  const auto side = nlohmann::json::parse(read(path("out.json")));
  EXPECT_EQ(side["run"]["status"], "ok");
  EXPECT_EQ(side["run"]["plant"], "analytic");
  EXPECT_EQ(side["scenario"]["impedance"]["kt"], 90.0);
  EXPECT_NE(r.err.find("first_contact_s        5.0"), std::string::npos) << r.err;
  EXPECT_NEAR(side["run"]["metrics"]["first_contact_s"].get<double>(), 5.0, 1e-3);
  EXPECT_NE(r.err.find("real-time factor"), std::string::npos);
}

TEST_F(Cli, TwoRunsGiveByteIdenticalCsv) {
  ASSERT_EQ(run("run --scenario paper --duration 6 --csv " + path("a.csv")).code, 0);
  ASSERT_EQ(run("run --scenario paper --duration 6 --csv " + path("b.csv")).code, 0);
  EXPECT_EQ(read(path("a.csv")), read(path("b.csv")));
}

TEST_F(Cli, CsvToStandardOutput) {
  const Result r = run("run --scenario paper-no-wall --duration 0.01 --sample 0.005 --csv - -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1 + 3);  // header, t = 0, 0.005, 0.01
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(Cli, ShorthandFlagsAndSetsApply) {
  ASSERT_EQ(
      run("run --impedance off --wall on --set wall.ke=1000 --duration 8 --csv " + path("o.csv"))
          .code,
      0);
  const auto side = nlohmann::json::parse(read(path("o.json")));
  EXPECT_EQ(side["scenario"]["impedance"]["enabled"], false);
  EXPECT_EQ(side["scenario"]["wall"]["ke"], 1000.0);
  EXPECT_EQ(side["scenario"]["sim"]["duration"], 8.0);
}

TEST_F(Cli, DurationPastTheTrajectoryHoldsItsFinalPoint) {
  const Result r = run("run --scenario paper-no-wall --duration 16 --sample 0.5 --csv - -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string last = r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1);
  EXPECT_EQ(last.rfind("16,", 0), 0u) << last;
  EXPECT_NE(last.find(",0.4,-0.2,"), std::string::npos) << last;  // xd, yd held at the end
}

TEST_F(Cli, UnknownKeyIsBadInputAndWritesNothing) {
  const Result r = run("run --set impedance.kk=5 --csv " + path("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown key 'impedance.kk'"), std::string::npos) << r.err;
  EXPECT_TRUE(nothingWritten());
}

TEST_F(Cli, OutOfRangeNamesFieldValueAndRange) {
  const Result r = run("run --set wall.ke=-5 --csv " + path("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("wall.ke = -5 is out of range: allowed 0 to 1e+08 N/m"), std::string::npos)
      << r.err;
  EXPECT_TRUE(nothingWritten());
}

TEST_F(Cli, UnstableStepIsRefused) {
  const Result r = run("run --step 0.001 --csv " + path("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unstable"), std::string::npos) << r.err;
  EXPECT_TRUE(nothingWritten());
}

TEST_F(Cli, SampleMustBeAMultipleOfTheStep) {
  const Result r = run("run --sample 0.00015 --csv " + path("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sample = 0.00015 s must be a positive whole multiple"), std::string::npos)
      << r.err;
  EXPECT_TRUE(nothingWritten());
}

TEST_F(Cli, BadFlagValuesAndUnknownScenarios) {
  EXPECT_EQ(run("run --impedance maybe").code, 2);
  EXPECT_EQ(run("run --duration abc").code, 2);
  EXPECT_EQ(run("fly").code, 2);
  const Result r = run("run --scenario nosuch");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown scenario 'nosuch'"), std::string::npos) << r.err;
  const Result f = run("run --scenario " + path("missing.json"));
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("cannot read scenario file"), std::string::npos) << f.err;
}

TEST_F(Cli, ScenarioFileWithUnknownKeyIsRefused) {
  std::ofstream(path("s.json")) << R"({"wall": {"stiffness": 10}})";
  const Result r = run("run --scenario " + path("s.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown key 'wall.stiffness'"), std::string::npos) << r.err;
}

TEST_F(Cli, UnwritableCsvPathIsACleanError) {
  const Result r = run("run --csv /nonexistent-dir/out.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot write '/nonexistent-dir/out.csv'"), std::string::npos) << r.err;
}

TEST_F(Cli, FullDiskExitsFourAndLeavesNoPartialFile) {
  // A real write failure: files limited to 20 KB (ulimit -f counts 1 KB blocks in bash), SIGXFSZ
  // ignored so write() fails with EFBIG as on a full disk.
  const std::string cmd = "bash -c \"trap '' XFSZ; ulimit -f 20; exec " + std::string(IMPLAB_CLI) +
                          " run --duration 2 --csv " + path("f.csv") + "\" 2> " + path("err");
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 4);
  const std::string err = read(path("err"));
  EXPECT_NE(err.find("cannot write '" + path("f.csv") + "'"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(path("f.csv")));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(Cli, DivergenceExitsThreeAndKeepsTheCsv) {
  const Result r = run("run --set impedance.mt=0.001 --set wall.ke=1e8 --csv " + path("d.csv"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("simulation diverged at t = "), std::string::npos) << r.err;
  const auto side = nlohmann::json::parse(read(path("d.json")));
  EXPECT_EQ(side["run"]["status"], "diverged");
  EXPECT_NE(side["run"]["message"].get<std::string>().find("diverged at t ="), std::string::npos);
  const std::string csv = read(path("d.csv"));
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 4000);  // rows up to contact at ~5 s
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
}

TEST_F(Cli, SidecarReproducesTheRun) {
  ASSERT_EQ(run("run --set impedance.kt=60 --duration 7 --csv " + path("a.csv")).code, 0);
  ASSERT_EQ(run("run --scenario " + path("a.json") + " --csv " + path("b.csv")).code, 0);
  EXPECT_EQ(read(path("a.csv")), read(path("b.csv")));
}

TEST_F(Cli, ListShowsScenariosAndKeys) {
  const Result r = run("list");
  ASSERT_EQ(r.code, 0);
  for (const char* s :
       {"paper-no-impedance", "paper-no-wall", "impedance.kt", "N/m", "wall.normal_deg"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST_F(Cli, HelpExitsZero) {
  EXPECT_EQ(run("--help").code, 0);
  const Result r = run("run --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--scenario"), std::string::npos);
}

}  // namespace
