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

// ---------------------------------------------------------------------------------------------
// sweep and merge

// A short sweep whose runs reach the wall (the ramp starts 5 mm from it).
const std::string kSweep =
    "sweep --duration 0.2 --set trajectory.x0=0.197 --grid impedance.kt=log:10:1000:3 "
    "--grid wall.ke=[500,5000] -q ";

TEST_F(Cli, SweepWritesOneRowPerRunAndItsRecord) {
  const Result r = run(kSweep + "--out " + path("s.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // -q
  const std::string csv = read(path("s.csv"));
  EXPECT_EQ(csv.rfind("run,impedance.kt,wall.ke,status,first_contact_s,peak_force_n,"
                      "impact_peak_n,final_force_n,predicted_force_n,final_error_n,overshoot_n,"
                      "settling_time_s,contact_losses,max_penetration_m,out_of_reach_s,"
                      "max_tracking_error_m,message\n",
                      0),
            0u)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 6);
  // The product, the last key fastest; the log grid's ends exact (shortest form: "10", "1000").
  EXPECT_NE(csv.find("\n0,10,500,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,10,5000,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n2,100,500,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n5,1000,5000,ok,"), std::string::npos) << csv;
  const auto rec = nlohmann::json::parse(read(path("s.json")));
  EXPECT_EQ(rec["sweep"]["scenario"]["sim"]["duration"], 0.2);
  EXPECT_EQ(rec["sweep"]["grid"][0]["spec"], "impedance.kt=log:10:1000:3");
  EXPECT_EQ(rec["sweep"]["grid"][1]["values"], nlohmann::json::parse("[500,5000]"));
  EXPECT_TRUE(rec["sweep"]["random"].is_null());
  EXPECT_EQ(rec["sweep"]["runs"], 6);
  EXPECT_EQ(rec["output"]["shard"], "1/1");
  EXPECT_EQ(rec["output"]["rows"], 6);
  EXPECT_TRUE(rec["output"]["version"].is_string());
  EXPECT_TRUE(rec["output"]["wall_clock_s"].is_number());
}

TEST_F(Cli, SweepIsByteIdenticalForOneAndFourJobs) {
  ASSERT_EQ(run(kSweep + "--jobs 1 --out " + path("a.csv")).code, 0);
  ASSERT_EQ(run(kSweep + "--jobs 4 --out " + path("b.csv")).code, 0);
  EXPECT_EQ(read(path("a.csv")), read(path("b.csv")));
  const Result out = run(kSweep + "--jobs 3 --out -");  // to stdout: the same bytes, no record
  ASSERT_EQ(out.code, 0) << out.err;
  EXPECT_EQ(out.out, read(path("a.csv")));
}

TEST_F(Cli, ShardsMergeIntoTheUnshardedSweepByteForByte) {
  ASSERT_EQ(run(kSweep + "--out " + path("all.csv")).code, 0);
  for (int k = 1; k <= 3; ++k)
    ASSERT_EQ(run(kSweep + "--shard " + std::to_string(k) + "/3 --out " +
                  path("s" + std::to_string(k) + ".csv"))
                  .code,
              0);
  const std::string s2 = read(path("s2.csv"));
  EXPECT_EQ(std::count(s2.begin(), s2.end(), '\n'), 1 + 2);  // runs 1 and 4
  const Result m = run("merge " + path("s3.csv") + " " + path("s1.csv") + " " + path("s2.csv") +
                       " --out " + path("m.csv"));
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(read(path("m.csv")), read(path("all.csv")));
  const auto rec = nlohmann::json::parse(read(path("m.json")));
  EXPECT_EQ(rec["sweep"], nlohmann::json::parse(read(path("all.json")))["sweep"]);
  EXPECT_EQ(rec["output"]["merged_from"].size(), 3u);
}

TEST_F(Cli, MergeRefusesMissingDuplicateAndForeignShards) {
  for (int k = 1; k <= 3; ++k)
    ASSERT_EQ(run(kSweep + "--shard " + std::to_string(k) + "/3 --out " +
                  path("s" + std::to_string(k) + ".csv"))
                  .code,
              0);
  const std::string s1 = path("s1.csv"), s2 = path("s2.csv"), s3 = path("s3.csv");
  auto refused = [&](const std::string& args, const std::string& why) {
    const Result r = run("merge " + args + " --out " + path("m.csv"));
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("m.csv")));
    EXPECT_FALSE(fs::exists(path("m.json")));
  };
  refused(s1 + " " + s3, "row 1 of 6 is missing");
  refused(s1 + " " + s2 + " " + s2 + " " + s3, "given twice");
  // Another sweep: the same grid, another base (a --set differs).
  ASSERT_EQ(run(kSweep + "--set wall.be=0.2 --shard 2/3 --out " + path("x2.csv")).code, 0);
  refused(s1 + " " + path("x2.csv") + " " + s3, "from another sweep");
  // The same sweep cut into another number of shards.
  ASSERT_EQ(run(kSweep + "--shard 2/2 --out " + path("h2.csv")).code, 0);
  refused(s1 + " " + path("h2.csv"), "shard 2/2");
  // A shard without its record, and one cut short.
  fs::copy_file(s2, path("bare.csv"));
  refused(s1 + " " + path("bare.csv") + " " + s3, "has no record");
  const std::string cut = read(s2);
  std::ofstream(s2, std::ios::trunc) << cut.substr(0, cut.find('\n') + 1);
  refused(s1 + " " + s2 + " " + s3, "row 1 of 6 is missing");
}

TEST_F(Cli, SweepBadSpecsAreExitTwoAndWriteNothing) {
  const std::string base = "sweep --duration 0.2 --out " + path("x.csv") + " ";
  const std::pair<const char*, const char*> cases[] = {
      {"--grid impedance.kk=1:2:3", "unknown key 'impedance.kk'"},
      {"--grid wall.ke=1:2:0", "COUNT = 0 must be at least 1"},
      {"--grid wall.ke=log:0:10:3", "log needs START > 0"},
      {"--grid wall.ke=log:10:-1:3", "log needs STOP > 0"},
      {"--grid wall.ke=10:1:3", "STOP = 1 is less than START = 10"},
      {"--grid sim.plant=1:2:3", "'sim.plant' is not numeric"},
      {"--grid wall.ke=1:2:3 --shard 4/3", "--shard = '4/3' must be K/N"},
      {"--grid wall.ke=1:2:3 --shard x", "--shard = 'x'"},
      {"--grid wall.ke=1:2:3 --seed 4", "--seed is only for --random"},
      {"--grid wall.ke=1:2:3 --random 0", "--random = 0 must be at least 1"},
      {"--grid wall.ke=1:2:3 --jobs 0", "--jobs = 0 must be at least 1"},
      {"--set wall.ke=-1 --grid impedance.kt=1:2:3", "wall.ke = -1 is out of range"},
      {"-q", "at least one --grid"},
  };
  for (const auto& [args, why] : cases) {
    const Result r = run(base + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(why), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(nothingWritten()) << args;
  }
}

TEST_F(Cli, SweepRowsForRefusedAndDivergedRuns) {
  const Result r =
      run("sweep -q --duration 0.05 --set trajectory.type=hold --set trajectory.x0=0.21 "
          "--grid sim.step=[1e-4,1e-3] --grid wall.ke=[2000,1e7] --out " +
          path("d.csv"));
  ASSERT_EQ(r.code, 0) << r.err;  // every row written: a failed run is a row, not an abort
  const std::string csv = read(path("d.csv"));
  // Shortest round-trip text, as std::to_chars writes it: 1e-04, 1e+07.
  EXPECT_NE(csv.find("\n0,1e-04,2000,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,1e-04,1e+07,diverged,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n2,0.001,2000,refused,,,,,,,,,,,,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("diverged at t = "), std::string::npos);
  EXPECT_NE(csv.find("unstable"), std::string::npos);
  const auto rec = nlohmann::json::parse(read(path("d.json")));
  EXPECT_EQ(rec["output"]["diverged"], 1);
  EXPECT_EQ(rec["output"]["refused"], 2);
}

TEST_F(Cli, RandomSweepIsTheSameForASeedAndInRange) {
  const std::string args =
      "sweep -q --duration 0.01 --grid impedance.kt=log:10:1000:2 --grid wall.ke=100:200:2 "
      "--random 20 --seed 7 --out -";
  const Result a = run(args), b = run(args + " --jobs 1");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  std::istringstream in(a.out);
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    double kt = 0, ke = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%*d,%lf,%lf", &kt, &ke), 2) << line;
    EXPECT_GE(kt, 10.0);
    EXPECT_LE(kt, 1000.0);
    EXPECT_GE(ke, 100.0);
    EXPECT_LT(ke, 200.0);
    ++rows;
  }
  EXPECT_EQ(rows, 20);
  EXPECT_NE(run(args.substr(0, args.find("--seed")) + "--seed 8 --out -").out, a.out);
}

TEST_F(Cli, SweepProgressIsALineAtEachTenthOffATerminal) {
  const Result r = run("sweep --duration 0.01 --grid impedance.kt=1:10:20 --out " + path("p.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 10 + 1) << r.err;  // + the summary
  EXPECT_NE(r.err.find("sweep 20/20 runs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("20 runs (20 ok, 0 diverged, 0 refused)"), std::string::npos) << r.err;
}

TEST_F(Cli, RunRecordHoldsEveryMetric) {
  ASSERT_EQ(run("run -q --duration 1 --csv " + path("r.csv")).code, 0);
  const auto m = nlohmann::json::parse(read(path("r.json")))["run"]["metrics"];
  for (const char* k :
       {"first_contact_s", "peak_force_n", "impact_peak_n", "final_force_n", "predicted_force_n",
        "final_error_n", "overshoot_n", "settling_time_s", "contact_losses", "max_penetration_m",
        "out_of_reach_s", "max_tracking_error_m"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_TRUE(m["first_contact_s"].is_null());  // no contact within 1 s: empty is null
  EXPECT_TRUE(m["settling_time_s"].is_null());
  EXPECT_EQ(m["contact_losses"], 0);
}

}  // namespace
