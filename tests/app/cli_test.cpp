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
  EXPECT_NE(r.err.find("first contact      5.0"), std::string::npos) << r.err;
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

// A reference made from the run's own CSV (t, x, y, fx, fy are its columns 0, 1, 2, 7, 8) with
// x moved by dx: the comparison must report an x error of exactly dx.
std::string shiftedReference(const std::string& csv, double dx) {
  std::istringstream in(csv);
  std::string line, out = "time,X,y,fx,fy\n";
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    std::ostringstream row;
    row.precision(17);
    row << cells[0] << "," << std::stod(cells[1]) + dx << "," << cells[2] << "," << cells[7] << ","
        << cells[8] << "\n";
    out += row.str();
  }
  return out;
}

TEST_F(Cli, CompareReportsTheErrorsAndHoldsTheTolerance) {
  ASSERT_EQ(run("run --scenario paper --duration 6 --csv " + path("own.csv") + " -q").code, 0);
  { std::ofstream(path("ref.csv")) << shiftedReference(read(path("own.csv")), 0.001); }
  Result r = run("run --scenario paper --duration 6 -q --compare " + path("ref.csv") +
                 " --tolerance-m 0.0015 --tolerance-n 1e-9 --csv " + path("out.csv"));
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  // x: 6001 samples, RMS = max = 1 mm; y and the forces: zero error.
  EXPECT_NE(r.out.find("  x          6001        0.001 m        0.001 m"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  fx         6001            0 N            0 N"), std::string::npos)
      << r.out;
  const auto side = nlohmann::json::parse(read(path("out.json")));
  EXPECT_NEAR(side["compare"]["columns"]["x"]["rms"].get<double>(), 0.001, 1e-12);
  EXPECT_EQ(side["compare"]["columns"]["y"]["max"].get<double>(), 0.0);

  r = run("run --scenario paper --duration 6 -q --compare " + path("ref.csv") +
          " --tolerance-m 0.0005");
  EXPECT_EQ(r.code, 5) << r.err << r.out;
  EXPECT_NE(r.out.find("EXCEEDED 0.0005 m"), std::string::npos) << r.out;
}

TEST_F(Cli, CompareRefusesBadReferencesAndWritesNothing) {
  const std::pair<const char*, const char*> cases[] = {
      {"t,a,b\n0,1,2\n", "no usable column"},
      {"t,x\n0,1\n0,2\n", "time is not strictly increasing"},
      {"t,x\n20,1\n21,1\n", "no overlap with the run"},
  };
  fs::create_directories(dir_ / "refs");
  for (const auto& [text, reason] : cases) {
    const std::string ref = (dir_ / "refs" / "ref.csv").string();
    std::ofstream(ref) << text;
    const Result r = run("run --scenario paper --compare " + ref + " --csv " + path("out.csv"));
    EXPECT_EQ(r.code, 2) << text;
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("out.csv")));
    EXPECT_FALSE(fs::exists(path("out.json")));
  }
  const Result r = run("run --scenario paper --tolerance-m 0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--tolerance-m needs --compare"), std::string::npos) << r.err;
}

TEST_F(Cli, MeasureWritesBodeCsvAndTheFit) {
  const Result r = run("measure --scenario paper --sweep 8 --tail 8 --points 20 --out " +
                       path("bode.csv") + " --plot " + path("bode.svg"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read(path("bode.csv"));
  EXPECT_EQ(csv.rfind("frequency_hz,achieved_mag_m_per_n,achieved_phase_deg,target_mag_m_per_n,"
                      "target_phase_deg,",
                      0),
            0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);
  const auto side = nlohmann::json::parse(read(path("bode.json")));
  EXPECT_EQ(side["fit"]["axis"], "x");
  EXPECT_NEAR(side["fit"]["k"].get<double>(), 90.0, 5.0);
  EXPECT_NEAR(side["fit"]["m"].get<double>(), 2.0, 0.2);
  EXPECT_GT(side["fit"]["r2"].get<double>(), 0.9);
  EXPECT_EQ(side["probe"]["kind"], "chirp");
  EXPECT_EQ(side["probe"]["f1_hz"], 50.0);
  EXPECT_EQ(side["scenario"]["wall"]["enabled"], false);
  EXPECT_NE(r.out.find("stiffness"), std::string::npos) << r.out;
  EXPECT_NE(read(path("bode.svg")).find("<svg"), std::string::npos);
}

TEST_F(Cli, MeasureBadOptionIsBadInputAndWritesNothing) {
  const Result r = run("measure --amplitude -2 --out " + path("bode.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("amplitude = -2"), std::string::npos) << r.err;
  EXPECT_TRUE(nothingWritten());
}

TEST_F(Cli, HelpExitsZero) {
  EXPECT_EQ(run("--help").code, 0);
  const Result r = run("run --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--scenario"), std::string::npos);
}

// The release comes from the project's CMake version; the commit is whatever the build's
// `git describe` said (the CI stage that installs the package compares it with the checkout).
TEST_F(Cli, VersionNamesTheReleaseAndTheCommit) {
  const Result r = run("--version");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string head = std::string("impedance-lab-cli ") + IMPLAB_PROJECT_VERSION + " (commit ";
  ASSERT_EQ(r.out.rfind(head, 0), 0u) << r.out;
  ASSERT_GE(r.out.size(), head.size() + 3) << r.out;
  EXPECT_EQ(r.out.substr(r.out.size() - 2), ")\n") << r.out;
  const std::string commit = r.out.substr(head.size(), r.out.size() - head.size() - 2);
  EXPECT_FALSE(commit.empty());
  EXPECT_EQ(commit.find_first_of(" ()\n"), std::string::npos) << commit;
}

}  // namespace
