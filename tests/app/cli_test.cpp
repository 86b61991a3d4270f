// The command line as a user runs it: exit codes, messages, files written or not, determinism.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "temp_dir_test.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

class Cli : public implab::test::TempDirTest {
 protected:
  // In the test's working folder, or in `cwd` when given (where a relative path would go).
  Result run(const std::string& args, const fs::path& cwd = {}) {
    const std::string out = (dir_ / "stdout").string(), err = (dir_ / "stderr").string();
    const std::string cd = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
    const std::string cmd = cd + std::string(IMPLAB_CLI) + " " + args + " > " + out + " 2> " + err;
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

// A FIFO of the test's own, read on a thread while the command writes to it.
class FifoReader {
 public:
  explicit FifoReader(std::string path) : path_(std::move(path)) {
    ok_ = ::mkfifo(path_.c_str(), 0600) == 0;
    if (ok_) thread_ = std::thread([this] { read(); });
  }
  bool ok() const { return ok_; }
  // Everything read; if the writer never came, opening the other end lets the reader return.
  std::string finish() {
    if (!ok_) return {};
    const int fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
    thread_.join();
    return data_;
  }

 private:
  void read() {
    const int fd = ::open(path_.c_str(), O_RDONLY);
    if (fd < 0) return;
    char buf[8192];
    for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) != 0;) {
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) break;
      data_.append(buf, size_t(n));
    }
    ::close(fd);
  }
  std::string path_, data_;
  bool ok_ = false;
  std::thread thread_;
};

std::vector<std::string> names(const fs::path& folder) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder)) out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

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
  // The same through the process's own descriptor (where /dev/stdout leads; here a file the shell
  // opened): written in place, no record beside it.
  const Result d =
      run("run --scenario paper-no-wall --duration 0.01 --sample 0.005 -q --csv "
          "/proc/self/fd/1");
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(d.out, r.out);
  EXPECT_TRUE(nothingWritten());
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
  const Result fly = run("fly");
  EXPECT_EQ(fly.code, 2);
  EXPECT_NE(fly.err.find("unknown subcommand 'fly'"), std::string::npos) << fly.err;
  EXPECT_NE(fly.err.find("run, measure"), std::string::npos) << fly.err;
  const Result r = run("run --scenario nosuch");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown scenario 'nosuch'"), std::string::npos) << r.err;
  const Result f = run("run --scenario " + path("missing.json"));
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("cannot read scenario file '" + path("missing.json") +
                       "': No such file or directory"),
            std::string::npos)
      << f.err;
  const Result d = run("run --scenario " + dir_.string() + "/");
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("it is a directory"), std::string::npos) << d.err;
}

TEST_F(Cli, ScenarioFileWithUnknownKeyIsRefused) {
  std::ofstream(path("s.json")) << R"({"wall": {"stiffness": 10}})";
  const Result r = run("run --scenario " + path("s.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown key 'wall.stiffness'"), std::string::npos) << r.err;
}

// The desktop program saves its kept runs in the scenario file: the CLI runs the scenario and
// ignores them, but refuses a malformed list, naming it, and writes nothing.
TEST_F(Cli, ScenarioFileWithKeptRunsRunsAndAMalformedListIsRefused) {
  std::ofstream(path("ks.json")) << R"({"impedance": {"kt": 90}, "sim": {"duration": 0.05},
      "kept_runs": [{"name": "Kt=45", "set": {"impedance.kt": 45}}]})";
  EXPECT_EQ(run("run --scenario " + path("ks.json") + " --csv " + path("k.csv") + " -q").code, 0);
  std::ofstream(path("bad.json")) << R"({"sim": {"duration": 0.05},
      "kept_runs": [{"name": "Kt=45", "set": {"impedance.kt": "stiff"}}]})";
  fs::remove(path("k.csv"));
  fs::remove(path("k.json"));
  const Result r = run("run --scenario " + path("bad.json") + " --csv " + path("b.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("kept_runs[0].set"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("b.csv")));
}

TEST_F(Cli, CsvInAMissingFolderExitsFourAndCreatesNothing) {
  const Result r = run("run --csv " + path("no-such-folder/out.csv"));
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("cannot write '" + path("no-such-folder/out.csv") + "'"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_TRUE(nothingWritten());
}

// A directory, or a folder that is not there, for any of the outputs: refused before the run
// with the path named, and nothing at all created (not even the outputs that could be written).
TEST_F(Cli, ADirectoryOrAMissingFolderAsAnyOutputExitsFour) {
  fs::create_directories(dir_ / "sub");
  fs::create_directories(dir_ / "sub.svg");
  std::vector<std::string> cases = {"--csv " + path("sub"),
                                    "--csv " + path("a.csv") + " --json " + path("sub"),
                                    "--csv " + path("a.csv") + " --json " + path("gone/r.json")};
#ifdef IMPLAB_CLI_DRAWS
  cases.push_back("--csv " + path("a.csv") + " --plot " + path("gone/p.png"));
  cases.push_back("--csv " + path("a.csv") + " --plot " + path("sub.svg"));
#endif
  for (const std::string& args : cases) {
    const Result r = run("run --duration 0.01 -q " + args);
    EXPECT_EQ(r.code, 4) << args;
    const std::string named = args.substr(args.rfind(' ') + 1);
    EXPECT_NE(r.err.find("cannot write '" + named + "'"), std::string::npos) << r.err;
    EXPECT_EQ(names(dir_), (std::vector<std::string>{"stderr", "stdout", "sub", "sub.svg"}))
        << args;
    EXPECT_TRUE(fs::is_empty(dir_ / "sub"));
    EXPECT_TRUE(fs::is_empty(dir_ / "sub.svg"));
  }
#ifdef IMPLAB_CLI_DRAWS
  const Result f = run("figure paper --out " + path("sub.svg"));
  EXPECT_EQ(f.code, 4);
  EXPECT_NE(f.err.find("cannot write '" + path("sub.svg") + "'"), std::string::npos) << f.err;
  EXPECT_TRUE(fs::is_empty(dir_ / "sub.svg"));
#endif
}

TEST_F(Cli, CsvIntoAFifoReachesTheReaderAndGetsNoRecordBesideIt) {
  FifoReader fifo(path("rows.csv"));
  ASSERT_TRUE(fifo.ok()) << std::strerror(errno);
  const Result r = run("run --scenario paper-no-wall --duration 0.01 --sample 0.005 -q --csv " +
                       path("rows.csv"));
  const std::string got = fifo.finish();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(got.rfind("t,x,y,", 0), 0u) << got;
  EXPECT_EQ(std::count(got.begin(), got.end(), '\n'), 1 + 3);  // header, t = 0, 0.005, 0.01
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(path("rows.csv"))));
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"rows.csv", "stderr", "stdout"}));
}

TEST_F(Cli, CsvThroughASymlinkReplacesItsTargetAndTheLinkStays) {
  fs::create_directories(dir_ / "data");
  fs::create_symlink("data/run.csv", dir_ / "latest.csv");
  const Result r = run("run --duration 0.01 --sample 0.005 -q --csv " + path("latest.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "latest.csv"));
  EXPECT_EQ(fs::read_symlink(dir_ / "latest.csv"), "data/run.csv");
  const std::string csv = read(dir_ / "data" / "run.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3);
  EXPECT_EQ(names(dir_ / "data"), std::vector<std::string>{"run.csv"});
  // A link to a regular file is a regular file's CSV: its record beside the name given.
  const auto side = nlohmann::json::parse(read(path("latest.json")));
  EXPECT_EQ(side["run"]["csv"], "latest.csv");
}

// Our own null device (major 1, minor 3, made by mknod in the test's folder; never /dev/null
// itself): the run exits 0, the node stays a character device and gets no record beside it.
TEST_F(Cli, CsvToANullDeviceExitsZeroAndWritesNoRecord) {
  if (::geteuid() != 0) GTEST_SKIP() << "making a device node with mknod(2) needs root";
  if (::mknod(path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
    GTEST_SKIP() << "mknod(2) refused here (" << std::strerror(errno) << ")";
  const Result r = run("run --duration 0.05 -q --csv " + path("null"));
  EXPECT_EQ(r.code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::lstat(path("null").c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(st.st_rdev, makedev(1, 3));
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"null", "stderr", "stdout"}));
  // --json writes the record where it is asked to, the device still getting none.
  ASSERT_EQ(run("run --duration 0.05 -q --csv " + path("null") + " --json " + path("r.json")).code,
            0);
  EXPECT_EQ(nlohmann::json::parse(read(path("r.json")))["run"]["csv"], "null");
  EXPECT_FALSE(fs::exists(path("null.json")));
}

TEST_F(Cli, JsonPutsTheRecordWhereItIsAsked) {
  fs::create_directories(dir_ / "records");
  Result r = run("run --scenario paper-no-wall --duration 0.01 --sample 0.005 -q --csv - --json " +
                 path("records/r.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1 + 3);  // the rows on stdout only
  auto rec = nlohmann::json::parse(read(path("records/r.json")));
  EXPECT_EQ(rec["run"]["csv"], "-");
  EXPECT_EQ(rec["run"]["steps"], 100);
  EXPECT_EQ(rec["scenario"]["name"], "paper-no-wall");
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"records", "stderr", "stdout"}));  // no -.json

  r = run("run --duration 0.01 -q --csv " + path("a.csv") + " --json " + path("records/a.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(path("a.csv")));
  EXPECT_FALSE(fs::exists(path("a.json"))) << "the record goes where --json says, not beside";
  EXPECT_EQ(nlohmann::json::parse(read(path("records/a.json")))["run"]["csv"], "a.csv");

  r = run("run --duration 0.01 -q --json -");  // no rows at all: the record alone, on stdout
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["run"]["csv"], nullptr);
  EXPECT_EQ(run("run --duration 0.01 --csv - --json -").code, 2);
}

TEST_F(Cli, PlotIntoAFifoAndThroughALink) {
#ifndef IMPLAB_CLI_DRAWS
  GTEST_SKIP() << "this impedance-lab-cli was built without Qt: no --plot";
#endif
  FifoReader fifo(path("plot.png"));
  ASSERT_TRUE(fifo.ok());
  const Result r = run("run --duration 0.02 -q --plot " + path("plot.png"));
  const std::string png = fifo.finish();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(png.rfind("\x89PNG\r\n\x1a\n", 0), 0u) << png.size() << " bytes";
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(path("plot.png"))));

  fs::create_directories(dir_ / "figs");
  fs::create_symlink("figs/run.svg", dir_ / "run.svg");
  const Result svg = run("run --duration 0.02 -q --plot " + path("run.svg"));
  ASSERT_EQ(svg.code, 0);
  // -q is quiet: none of Qt's headless chatter (XDG_RUNTIME_DIR, propagateSizeHints) either.
  EXPECT_EQ(svg.err, "");
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::is_symlink(dir_ / "run.svg"));
  EXPECT_NE(read(dir_ / "figs" / "run.svg").find("<svg"), std::string::npos);
}

// The decimal i·10^−d in fixed notation, built from its own digits, not from a product of doubles
// (that the text reads back to the row's own double, run_log_test checks).
std::string decimalTime(long i, int d) {
  std::string digits = std::to_string(i);
  if (digits.size() <= size_t(d)) digits = std::string(size_t(d) + 1 - digits.size(), '0') + digits;
  const size_t point = digits.size() - size_t(d);
  std::string text = digits.substr(0, point) + "." + digits.substr(point);
  while (text.back() == '0') text.pop_back();  // fixed notation, no trailing zeros: 0.0001, 5.01
  if (text.back() == '.') text.pop_back();
  return text;
}

std::vector<std::string> timeColumn(const std::string& csv) {
  std::vector<std::string> t;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) t.push_back(line.substr(0, line.find(',')));
  return t;
}

TEST_F(Cli, TimesReadAsWrittenAndLineUpAcrossSteps) {
  const Result fine =
      run("run --scenario paper-no-wall --step 1e-5 --sample 1e-5 --duration "
          "0.05 --csv - -q");
  const Result coarse =
      run("run --scenario paper-no-wall --step 1e-4 --sample 1e-4 --duration "
          "0.05 --csv - -q");
  ASSERT_EQ(fine.code, 0) << fine.err;
  ASSERT_EQ(coarse.code, 0) << coarse.err;
  const auto t5 = timeColumn(fine.out), t4 = timeColumn(coarse.out);
  ASSERT_EQ(t5.size(), 5001u);
  ASSERT_EQ(t4.size(), 501u);
  for (long i = 0; i < 5001; ++i) ASSERT_EQ(t5[size_t(i)], decimalTime(i, 5)) << "row " << i;
  for (long i = 0; i < 501; ++i) {
    ASSERT_EQ(t4[size_t(i)], decimalTime(i, 4)) << "row " << i;
    ASSERT_EQ(t4[size_t(i)], t5[size_t(10 * i)]) << "the same time at both steps";
  }
  EXPECT_EQ(t5[3], "0.00003");  // k·h in doubles: 3.0000000000000004e-05
  EXPECT_EQ(t4.back(), "0.05");
  // The issue's own case: 501000 steps of 1e-5 s are 5.01 s (the product prints 5.010000000000001).
  const Result r =
      run("run --scenario paper-no-wall --step 1e-5 --sample 0.01 --duration 5.01 "
          "--csv - -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto t = timeColumn(r.out);
  ASSERT_EQ(t.size(), 502u);
  for (long i = 0; i < 502; ++i) ASSERT_EQ(t[size_t(i)], decimalTime(i, 2)) << "row " << i;
  EXPECT_EQ(t.back(), "5.01");
}

TEST_F(Cli, TheDefaultRunsTimesAreTheMillisecondsAsWritten) {
  const Result r = run("run --scenario paper-no-wall --duration 2 --csv - -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto t = timeColumn(r.out);
  ASSERT_EQ(t.size(), 2001u);
  long unchanged = 0;
  for (long i = 0; i < 2001; ++i) {
    ASSERT_EQ(t[size_t(i)], decimalTime(i, 3)) << "row " << i;
    char buf[32];  // what the product k·h printed before: the same wherever it was exact
    const auto e = std::to_chars(buf, buf + sizeof buf, double(10 * i) * 1e-4);
    if (std::string(buf, e.ptr) == t[size_t(i)]) ++unchanged;
  }
  EXPECT_GT(unchanged, 1000);  // most rows: only the inexact products (0.009000000000000001) move
}

// The default row interval (1 ms) does not fit every step: with --step 3e-4 s the rows come every
// 1.2 ms (four steps), where the run used to be refused for a --sample nobody gave.
TEST_F(Cli, TheDefaultSampleFollowsAStepThatDoesNotDivideIt) {
  const Result r = run("run -q --step 3e-4 --duration 0.012 --csv " + path("s.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read(path("s.csv"));
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> t;
  while (std::getline(in, line)) t.push_back(std::stod(line.substr(0, line.find(','))));
  ASSERT_EQ(t.size(), 11u);  // 0, 1.2 ms, …, 12 ms
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], 1.2e-3 * double(i), 1e-12) << i;
  const auto record = nlohmann::json::parse(read(path("s.json")));
  EXPECT_NEAR(record["run"]["sample_s"].get<double>(), 1.2e-3, 1e-15);
  // A --sample given is still checked against the step.
  const Result given = run("run -q --step 3e-4 --sample 1e-3 --csv " + path("g.csv"));
  EXPECT_EQ(given.code, 2);
  EXPECT_NE(given.err.find("--sample = 0.001 s must be a positive whole multiple"),
            std::string::npos)
      << given.err;
}

TEST_F(Cli, FullDiskExitsFourAndLeavesNoPartialFile) {
  // A real write failure: files limited to 20 KB (ulimit -f counts 1 KB blocks in bash), as a user
  // sets it, with SIGXFSZ at its default (killing the process): the CLI ignores it itself, so
  // write() fails with EFBIG as on a full disk. An older file of that name is kept.
  { std::ofstream(path("f.csv")) << "old\n"; }
  const std::string cmd = "bash -c \"ulimit -f 20; exec " + std::string(IMPLAB_CLI) +
                          " run --duration 2 --csv " + path("f.csv") + "\" 2> " + path("err");
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 4);
  const std::string err = read(path("err"));
  EXPECT_NE(err.find("cannot write '" + path("f.csv") + "'"), std::string::npos) << err;
  EXPECT_EQ(read(path("f.csv")), "old\n");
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
  // -q: the error alone, no summary.
  const Result q = run("run -q --set impedance.mt=0.001 --set wall.ke=1e8 --csv " + path("q.csv"));
  EXPECT_EQ(q.code, 3);
  EXPECT_NE(q.err.find("simulation diverged at t = "), std::string::npos) << q.err;
  EXPECT_EQ(q.err.find("peak_force_n"), std::string::npos) << q.err;
  EXPECT_EQ(std::count(q.err.begin(), q.err.end(), '\n'), 1) << q.err;
}

// Ctrl+C (SIGINT) or a kill (SIGTERM) in the middle of a run or a sweep: the process ends by that
// signal, the user's file is as it was, and no temporary is left beside it.
TEST_F(Cli, AnInterruptedRunOrSweepLeavesTheUsersFilesAndNoTemporary) {
  std::ofstream(path("r.csv")) << "mine\n";
  std::ofstream(path("r.json")) << "{}\n";
  const std::string commands[] = {
      "run --duration 100000 --csv " + path("r.csv"),
      "sweep -q --grid impedance.kt=log:10:1000:60 --grid wall.ke=log:100:1e5:60 --out " +
          path("r.csv")};
  for (const char* sig : {"INT", "TERM"}) {
    for (const std::string& args : commands) {
      SCOPED_TRACE(std::string(sig) + ": " + args);
      const std::string cmd = std::string("timeout --preserve-status -s ") + sig + " 1 " +
                              IMPLAB_CLI + " " + args + " 2> " + path("err");
      const int status = std::system(cmd.c_str());
      ASSERT_TRUE(WIFEXITED(status));
      EXPECT_EQ(WEXITSTATUS(status), 128 + (std::string(sig) == "INT" ? SIGINT : SIGTERM));
      EXPECT_EQ(read(path("r.csv")), "mine\n");
      EXPECT_EQ(read(path("r.json")), "{}\n");
      for (const auto& e : fs::directory_iterator(dir_))
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    }
  }
}

TEST_F(Cli, TheRowsAndTheRecordInOneFileAreRefused) {
  std::ofstream(path("x.csv")) << "mine\n";
  const Result r = run("run --duration 0.1 --csv " + path("x.csv") + " --json " + path("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("' are the same file: one would replace the other"), std::string::npos)
      << r.err;
  EXPECT_EQ(read(path("x.csv")), "mine\n");
}

// An output that is an input (or another output), however it is spelt, is refused with exit 2
// before anything is run or written: the user's files stay as they were and nothing is created.
TEST_F(Cli, AnOutputThatIsAnInputIsRefusedAndTheInputIsKept) {
  const std::string scenario = R"({"sim": {"duration": 0.1}, "kept_runs": []})";
  std::ofstream(path("tune.json")) << scenario;
  std::ofstream(path("ref.csv")) << "t,x\n0,0.1\n0.1,0.1\n";
  fs::create_directory(path("sub"));
  fs::create_symlink("../tune.json", path("sub/link.json"));
  const std::string tune = path("tune.json"), dot = dir_.string() + "/./sub/../tune.json";
  const std::pair<std::string, std::string> cases[] = {
      // The record beside --csv would be tune.json, the scenario.
      {"run --scenario " + tune + " --csv " + path("tune.csv"),
       "the record beside --csv '" + tune + "' is the file of --scenario"},
      {"run --scenario " + tune + " --json " + dot, "is the file of --scenario"},
      {"run --scenario " + tune + " --json " + path("sub/link.json"), "is the file of --scenario"},
      {"run --scenario " + tune + " --csv " + tune, "--csv '" + tune + "' is the file of"},
      {"run --duration 0.1 --compare " + path("ref.csv") + " --csv " + path("ref.csv"),
       "is the file of --compare"},
      {"run --duration 0.1 --csv " + path("a.csv") + " --json " + dir_.string() + "/./a.csv",
       "' are the same file: one would replace the other"},
      {"sweep --scenario " + tune + " --grid impedance.kt=[10,20] --out " + path("tune.csv"),
       "the record beside --out '" + tune + "' is the file of --scenario"},
      {"measure --scenario " + tune + " --out " + path("tune.csv"), "is the file of --scenario"},
  };
  for (const auto& [args, why] : cases) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(why), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(read(tune), scenario) << args;
    EXPECT_EQ(read(path("ref.csv")), "t,x\n0,0.1\n0.1,0.1\n") << args;
    for (const char* made : {"tune.csv", "a.csv", "a.json"}) EXPECT_FALSE(fs::exists(path(made)));
  }
  // merge: --out may be neither a shard nor a shard's record.
  const std::string grid = "sweep -q --duration 0.1 --grid impedance.kt=[10,20] --shard ";
  ASSERT_EQ(run(grid + "1/2 --out " + path("s1.csv")).code, 0);
  ASSERT_EQ(run(grid + "2/2 --out " + path("s2.csv")).code, 0);
  const std::string s1 = read(path("s1.csv")), r2 = read(path("s2.json"));
  const std::string shards = "merge " + path("s1.csv") + " " + path("s2.csv") + " --out ";
  const Result m1 = run(shards + path("s1.csv"));
  EXPECT_EQ(m1.code, 2);
  EXPECT_NE(m1.err.find("is the file of a shard"), std::string::npos) << m1.err;
  const Result m2 = run(shards + path("s2.json"));
  EXPECT_EQ(m2.code, 2);
  EXPECT_NE(m2.err.find("is the file of a shard's record '" + path("s2.json") + "'"),
            std::string::npos)
      << m2.err;
  EXPECT_EQ(read(path("s1.csv")), s1);
  EXPECT_EQ(read(path("s2.json")), r2);
  // Two outputs into one stream would mix their bytes: refused.
  const Result mixed = run("run -q --duration 0.1 --csv - --json /dev/stdout");
  EXPECT_EQ(mixed.code, 2);
  EXPECT_NE(mixed.err.find("go into one stream: their bytes would mix"), std::string::npos)
      << mixed.err;
  // A dangling link is where its target will be: --json onto the CSV's link target is refused.
  fs::create_symlink("target.json", path("link.csv"));
  const Result dangling =
      run("run -q --duration 0.1 --csv " + path("link.csv") + " --json " + path("target.json"));
  EXPECT_EQ(dangling.code, 2);
  EXPECT_NE(dangling.err.find("are the same file"), std::string::npos) << dangling.err;
  EXPECT_FALSE(fs::exists(path("target.json")));
  // Standard output and devices are no file of the user's: allowed, and no record beside them.
  EXPECT_EQ(run("run -q --duration 0.1 --csv /dev/null --json /dev/null").code, 0);
  EXPECT_EQ(run(shards + "/dev/null").code, 0);
  EXPECT_FALSE(fs::exists("/dev/null.json"));
}

// An empty path (an unset shell variable: --csv "$OUT") is no path: refused with exit 2 before
// anything runs, naming the option, where it was taken for the option left out (exit 0 and no
// file, or the other outputs alone) or by measure for a file to write (exit 4). Run in the test's
// folder, so that a file made from the empty name would show there too.
TEST_F(Cli, AnEmptyPathIsRefusedNamingItsOption) {
  // merge's shards are real, in a folder of their own, so that only --out can be the refusal.
  fs::create_directory(dir_ / "shards");
  const std::string grid = "sweep -q --duration 0.01 --grid impedance.kt=[10,20] --shard ";
  ASSERT_EQ(run(grid + "1/2 --out " + path("shards/s1.csv")).code, 0);
  ASSERT_EQ(run(grid + "2/2 --out " + path("shards/s2.csv")).code, 0);
  const std::string shards = path("shards/s1.csv") + " " + path("shards/s2.csv");
  const std::string a = " --csv " + path("a.csv");
  const std::pair<std::string, std::string> cases[] = {
      {"run --duration 0.01 -q --csv ''", "--csv: the path is empty (a file, or - for stdout)"},
      {"run --duration 0.01 -q --csv '' --json '' --plot ''", "--csv: the path is empty"},
      {"run --duration 0.01 -q --json ''" + a, "--json: the path is empty"},
      {"run --duration 0.01 -q --csv '' --json " + path("r.json"), "--csv: the path is empty"},
      {"run --duration 0.01 -q --plot ''" + a, "--plot: the path is empty (FILE.png or FILE.svg)"},
      {"run --duration 0.01 -q --compare ''" + a, "--compare: the path is empty"},
      {"run --duration 0.01 -q --video ''" + a, "--video: the path is empty"},
      {"figure paper --out ''", "--out: the path is empty (FILE.png or FILE.svg)"},
      {"sweep -q --duration 0.01 --grid wall.ke=1:2:2 --out ''", "--out: the path is empty"},
      {"sweep -q --duration 0.01 --grid wall.ke=1:2:2 --out " + path("a.csv") +
           " --plot '' --map peak_force_n",
       "--plot: the path is empty"},
      {"merge " + shards + " --out ''", "--out: the path is empty (FILE.csv, or - for stdout)"},
      {"measure -q --sweep 1 --tail 0.1 --out ''", "--out: the path is empty (FILE.csv)"},
      {"measure -q --sweep 1 --tail 0.1 --out " + path("a.csv") + " --plot ''",
       "--plot: the path is empty"},
  };
  for (const auto& [args, why] : cases) {
    const Result r = run(args, dir_);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(names(dir_), (std::vector<std::string>{"shards", "stderr", "stdout"})) << args;
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().filename() != "shards") fs::remove(e.path());  // a case's file, if any
    }
  }
  EXPECT_EQ(names(dir_ / "shards"),
            (std::vector<std::string>{"s1.csv", "s1.json", "s2.csv", "s2.json"}));
}

// The README's example of that refusal is what the program prints, word for word: run as the
// README has it, in a folder holding tune.json, the line is in the README's text.
TEST_F(Cli, TheReadmesRecordBesideTheCsvMessageIsTheProgramsOwn) {
  std::ofstream(path("tune.json")) << R"({"sim": {"duration": 0.1}})";
  const Result r = run("run --scenario tune.json --csv tune.csv", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--csv 'tune.json' is the file of --scenario 'tune.json'"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"stderr", "stdout", "tune.json"}));
  // From the build's own setting: __FILE__ is relative where the build was configured with a
  // relative source path (CI's clean clone), and the tests do not run from the source folder.
  const fs::path readme = IMPLAB_README;
  const std::string text = read(readme);
  ASSERT_FALSE(text.empty()) << readme;
  ASSERT_FALSE(r.err.empty());
  EXPECT_NE(text.find("\n" + r.err), std::string::npos) << "README.md lacks the line\n" << r.err;
}

TEST_F(Cli, SweepAndMeasureRefuseAnUnwritablePlotBeforeWritingAnything) {
  std::ofstream(path("keep.csv")) << "mine\n";
  std::ofstream(path("keep.json")) << "{}\n";
  const std::string plot = path("nofolder") + "/m.png";
#ifdef IMPLAB_CLI_DRAWS
  const int refused = 4;  // the plot's place cannot be written
#else
  const int refused = 2;  // a build without Qt refuses --plot itself, before anything runs
#endif
  const Result s = run("sweep -q --grid impedance.kt=1:2:3 --duration 0.1 --out " +
                       path("keep.csv") + " --plot " + plot + " --map peak_force_n");
  EXPECT_EQ(s.code, refused) << s.err;
  if (refused == 4) {
    EXPECT_NE(s.err.find("nofolder"), std::string::npos) << s.err;
  }
  const Result m = run("measure -q --out " + path("keep.csv") + " --plot " + plot);
  EXPECT_EQ(m.code, refused) << m.err;
  EXPECT_EQ(read(path("keep.csv")), "mine\n");
  EXPECT_EQ(read(path("keep.json")), "{}\n");
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(Cli, SidecarReproducesTheRun) {
  ASSERT_EQ(run("run --set impedance.kt=60 --duration 7 --csv " + path("a.csv")).code, 0);
  ASSERT_EQ(run("run --scenario " + path("a.json") + " --csv " + path("b.csv")).code, 0);
  EXPECT_EQ(read(path("a.csv")), read(path("b.csv")));
}

// A scripted experiment: the file's events run, the record holds them with the scenario at t = 0,
// and the record replays to the same bytes. Without the events the CSV differs (they acted).
TEST_F(Cli, ScenarioEventsRunAndTheRecordReplaysThem) {
  {
    std::ofstream f(path("exp.json"));
    f << R"({"name": "scripted", "sim": {"duration": 6.5},
             "events": [{"t": 5.2, "set": {"impedance.kt": 45, "impedance.dt": 20}},
                        {"t": 5.6, "set": {"wall.x": 0.21}},
                        {"step": 58000, "perturbation": {"anchor": [0.2, -0.1], "on": true}},
                        {"t": 6.1, "reset": true}]})";
  }
  ASSERT_EQ(run("run -q --scenario " + path("exp.json") + " --csv " + path("a.csv")).code, 0);
  const auto rec = nlohmann::json::parse(read(path("a.json")));
  ASSERT_EQ(rec["events"].size(), 4u);
  EXPECT_EQ(rec["events"][0]["step"], 52000);
  EXPECT_EQ(rec["events"][3]["reset"], true);
  EXPECT_EQ(rec["scenario"]["impedance"]["kt"], 90.0);  // the scenario at t = 0
  ASSERT_EQ(run("run -q --scenario " + path("a.json") + " --csv " + path("b.csv")).code, 0);
  EXPECT_TRUE(read(path("a.csv")) == read(path("b.csv")));
  ASSERT_EQ(run("run -q --duration 6.5 --csv " + path("plain.csv")).code, 0);
  EXPECT_NE(read(path("plain.csv")), read(path("a.csv")));
}

// A record keeps the CSV's row interval: replayed without --sample it writes the same rows; a
// --sample given wins. 0.2 s at 0.01 s: 21 rows and the header.
TEST_F(Cli, ARecordReplaysAtTheSampleItsCsvWasWrittenWith) {
  ASSERT_EQ(run("run -q --duration 0.2 --sample 0.01 --csv " + path("a.csv")).code, 0);
  ASSERT_EQ(run("run -q --scenario " + path("a.json") + " --csv " + path("b.csv")).code, 0);
  EXPECT_TRUE(read(path("a.csv")) == read(path("b.csv")));
  const std::string a = read(path("a.csv"));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 22);
  ASSERT_EQ(
      run("run -q --scenario " + path("a.json") + " --sample 0.1 --csv " + path("c.csv")).code, 0);
  const std::string c = read(path("c.csv"));
  EXPECT_EQ(std::count(c.begin(), c.end(), '\n'), 4);  // 0, 0.1, 0.2 and the header
  // A --step that the record's interval does not fit: named as the record's, not as --sample.
  const Result misfit =
      run("run -q --scenario " + path("a.json") + " --step 3e-4 --csv " + path("d.csv"));
  EXPECT_EQ(misfit.code, 2);
  EXPECT_NE(misfit.err.find("the record's run.sample_s = 0.01 s is not a positive whole multiple "
                            "of sim.step = 3e-04 s; give --sample S"),
            std::string::npos)
      << misfit.err;
}

// live.policy = filter in a scenario file with an event: the run works, is deterministic (two runs
// and the replay of its record give the same bytes), differs from the instant run, and the record
// keeps the policy. A bad live.tau is bad input.
TEST_F(Cli, FilterPolicyWithAnEventRunsDeterministicallyAndReplays) {
  {
    std::ofstream f(path("gentle.json"));
    f << R"({"name": "gentle", "sim": {"duration": 6.5}, "live": {"policy": "filter", "tau": 0.2},
             "events": [{"t": 5.5, "set": {"impedance.dt": 200}}]})";
  }
  ASSERT_EQ(run("run -q --scenario " + path("gentle.json") + " --csv " + path("a.csv")).code, 0);
  ASSERT_EQ(run("run -q --scenario " + path("gentle.json") + " --csv " + path("b.csv")).code, 0);
  EXPECT_TRUE(read(path("a.csv")) == read(path("b.csv")));
  const auto rec = nlohmann::json::parse(read(path("a.json")));
  EXPECT_EQ(rec["scenario"]["live"]["policy"], "filter");
  EXPECT_EQ(rec["scenario"]["live"]["tau"], 0.2);
  ASSERT_EQ(run("run -q --scenario " + path("a.json") + " --csv " + path("c.csv")).code, 0);
  EXPECT_TRUE(read(path("a.csv")) == read(path("c.csv")));
  ASSERT_EQ(run("run -q --scenario " + path("gentle.json") + " --set live.policy=instant --csv " +
                path("i.csv"))
                .code,
            0);
  EXPECT_NE(read(path("i.csv")), read(path("a.csv")));
  const Result bad =
      run("run --scenario " + path("gentle.json") + " --set live.tau=0 --csv " + path("x.csv"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("live.tau = 0"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(path("x.csv")));
}

TEST_F(Cli, BadEventExitsTwoAndWritesNothing) {
  const char* bad[] = {
      R"({"events": [{"t": 99, "set": {"impedance.kt": 45}}]})",
      R"({"events": [{"t": 1, "set": {"impedance.kq": 45}}]})",
      R"({"events": [{"t": 1, "set": {"impedance.kt": -45}}]})",
      R"({"events": [{"t": 1, "bounce": true}]})",
  };
  const char* why[] = {"outside the run", "impedance.kq", "impedance.kt", "events[0].bounce"};
  for (int i = 0; i < 4; ++i) {
    {
      std::ofstream f(path("bad.json"));
      f << bad[i];
    }
    const Result r = run("run --scenario " + path("bad.json") + " --csv " + path("x.csv"));
    EXPECT_EQ(r.code, 2) << bad[i];
    EXPECT_NE(r.err.find(why[i]), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("x.csv")));
    EXPECT_FALSE(fs::exists(path("x.json")));
  }
  // --duration shortens the run below an event's time: refused the same way.
  {
    std::ofstream f(path("late.json"));
    f << R"({"events": [{"t": 10, "set": {"impedance.kt": 45}}]})";
  }
  EXPECT_EQ(
      run("run --duration 5 --scenario " + path("late.json") + " --csv " + path("x.csv")).code, 2);
}

TEST_F(Cli, ListShowsScenariosAndKeys) {
  const Result r = run("list");
  ASSERT_EQ(r.code, 0);
  for (const char* s :
       {"paper-no-impedance", "paper-no-wall", "impedance.kt", "N/m", "wall.normal_deg",
        "live.policy", "instant,slew,filter", "live.rate", "units/s", "live.tau"})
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
#ifdef IMPLAB_CLI_DRAWS
  const std::string plot = " --plot " + path("bode.svg");  // the Bode figure needs the Qt build
#else
  const std::string plot;
#endif
  const Result r = run("measure --scenario paper --sweep 8 --tail 8 --points 20 --out " +
                       path("bode.csv") + plot);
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
#ifdef IMPLAB_CLI_DRAWS
  EXPECT_NE(read(path("bode.svg")).find("<svg"), std::string::npos);
#endif
}

// run_log.h's one rule, as for run's CSV: a FIFO (or a device) gets no record beside it, so
// `--out /dev/null` never creates /dev/null.json.
TEST_F(Cli, MeasureIntoAFifoReachesTheReaderAndGetsNoRecordBesideIt) {
  FifoReader fifo(path("bode.csv"));
  ASSERT_TRUE(fifo.ok()) << std::strerror(errno);
  const Result r = run("measure --sweep 8 --tail 8 --points 20 -q --out " + path("bode.csv"));
  const std::string got = fifo.finish();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(got.rfind("frequency_hz,", 0), 0u) << got;
  EXPECT_EQ(std::count(got.begin(), got.end(), '\n'), 1 + 20);  // the header, 20 frequencies
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"bode.csv", "stderr", "stdout"}));
}

// A record's events count steps of its own sim.step: replayed with --step 5e-5, the change at
// t = 0.5 s (step 5000 of 1e-4 s) stays at t = 0.5 s, step 10000 of the new grid.
TEST_F(Cli, ARecordReplayedAtAnotherStepKeepsItsEventsTimes) {
  {
    std::ofstream f(path("tune.json"));
    f << R"({"sim": {"duration": 1}, "events": [{"t": 0.5, "set": {"impedance.dt": 20}}]})";
  }
  ASSERT_EQ(run("run -q --scenario " + path("tune.json") + " --csv " + path("a.csv")).code, 0);
  const auto rec = nlohmann::json::parse(read(path("a.json")));
  ASSERT_EQ(rec["events"][0]["step"], 5000);
  const Result r = run("run -q --scenario " + path("a.json") + " --step 5e-5 --csv " +
                       path("b.csv") + " --json " + path("b.rec.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto replay = nlohmann::json::parse(read(path("b.rec.json")));
  EXPECT_EQ(replay["scenario"]["sim"]["step"], 5e-5);
  EXPECT_EQ(replay["events"][0]["step"], 10000);
  // A time off the new grid is refused: step 5000 of 1e-4 s is not a whole number of 3e-4 s.
  const Result off = run("run -q --scenario " + path("a.json") +
                         " --step 3e-4 --sample 0.003 --csv " + path("c.csv"));
  EXPECT_EQ(off.code, 2);
  EXPECT_NE(off.err.find("events[0].step = 5000 counts steps of the file's sim.step"),
            std::string::npos)
      << off.err;
  EXPECT_FALSE(fs::exists(path("c.csv")));
}

// An option of whole numbers refuses a fraction or a number out of its range naming the range,
// where CLI11 alone said "Could not convert: --random = 1.5".
TEST_F(Cli, WholeNumberOptionsNameTheirRange) {
  const std::pair<std::string, std::string> cases[] = {
      {"sweep --grid wall.ke=1:2:3 --random 1.5",
       "--random: 1.5 is not a whole number: allowed 1 to 2^40"},
      {"sweep --grid wall.ke=1:2:3 --random 1e3", "--random: 1e3 must be written in digits"},
      {"sweep --grid wall.ke=1:2:3 --jobs 2.5",
       "--jobs: 2.5 is not a whole number: allowed 1 to 2147483647"},
      {"measure --points 1", "--points: 1 is out of range: allowed 2 to 10000"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = run(args + " --out " + path("o.csv"));
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(nothingWritten()) << args;
  }
}

// An empty number is refused as a non-number is, naming the option, where CLI11 took it for the
// option left out (--duration '' ran the default 15 s) or for 0 (--sample '' = 0 s). Every
// option the commands' help shows as a number, and at least the ones named here.
TEST_F(Cli, AnEmptyNumberIsRefusedNamingItsOption) {
  const std::pair<std::string, std::string> commands[] = {
      {"run",
       "run -q --set sim.duration=0.01 --video " + path("v.mp4") + " --csv " + path("a.csv")},
      {"sweep", "sweep -q --set sim.duration=0.01 --grid wall.ke=1:2:2 --out " + path("a.csv")},
      {"measure", "measure -q --out " + path("a.csv")},
  };
  std::vector<std::string> tried;
  for (const auto& [command, base] : commands) {
    std::istringstream help(run(command + " --help").out);
    for (std::string line; std::getline(help, line);) {
      std::istringstream words(line);
      std::string option, type;
      words >> option >> type;
      if (option.rfind("--", 0) != 0) continue;
      if (type.rfind("FLOAT", 0) != 0 && type.rfind("INT", 0) != 0 && type.rfind("UINT", 0) != 0)
        continue;
      tried.push_back(command + " " + option);
      const Result r = run(base + " " + option + " ''");
      EXPECT_EQ(r.code, 2) << command << " " << option << "\n" << r.err;
      EXPECT_NE(r.err.find(option + ": an empty value is not a number"), std::string::npos)
          << command << " " << option << "\n"
          << r.err;
      EXPECT_TRUE(nothingWritten()) << command << " " << option;
      fs::remove(path("a.csv"));
      fs::remove(path("a.json"));
    }
  }
  for (const char* named :
       {"run --duration", "run --step", "run --sample", "run --tolerance-m", "run --tolerance-n",
        "run --fps", "sweep --duration", "sweep --step", "sweep --random", "sweep --jobs",
        "measure --amplitude", "measure --sweep", "measure --f0", "measure --f1", "measure --tail",
        "measure --points"})
    EXPECT_NE(std::find(tried.begin(), tried.end(), named), tried.end()) << named;
  // --seed is a whole number read as text (up to 2^64 - 1): empty, it says so itself.
  const Result seed = run(commands[1].second + " --random 2 --seed ''");
  EXPECT_EQ(seed.code, 2);
  EXPECT_NE(seed.err.find("--seed = '' must be a whole number"), std::string::npos) << seed.err;
  EXPECT_TRUE(nothingWritten());
}

TEST_F(Cli, MeasureBadOptionIsBadInputAndWritesNothing) {
  const Result r = run("measure --amplitude -2 --out " + path("bode.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("amplitude = -2"), std::string::npos) << r.err;
  EXPECT_TRUE(nothingWritten());
  // A negative tail given is refused, not taken as the automatic tail its absence means.
  const Result tail = run("measure --tail -100 --out " + path("bode.csv"));
  EXPECT_EQ(tail.code, 2);
  EXPECT_NE(tail.err.find("--tail: -100 s is out of range: allowed 0 to 600 s"), std::string::npos)
      << tail.err;
  EXPECT_TRUE(nothingWritten());
  // "-" is not standard output here (the fit goes in the record beside the CSV): refused, where it
  // used to write a file named "-" in the working folder and no record.
  const Result dash = run("measure --out - --sweep 1 --tail 0.1");
  EXPECT_EQ(dash.code, 2);
  EXPECT_NE(dash.err.find("--out = '-' is not supported by measure"), std::string::npos)
      << dash.err;
  EXPECT_FALSE(fs::exists("-"));
  EXPECT_TRUE(dash.out.empty()) << dash.out;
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
  // A shard that is not there is named as itself, with the system's reason, not by its record.
  refused(s1 + " " + path("gone.csv") + " " + s3,
          "merge: cannot read shard '" + path("gone.csv") + "': No such file or directory");
  fs::create_directory(path("adir"));
  refused(s1 + " " + path("adir") + " " + s3,
          "merge: cannot read shard '" + path("adir") + "': it is a directory");
  const std::string cut = read(s2);
  std::ofstream(s2, std::ios::trunc) << cut.substr(0, cut.find('\n') + 1);
  refused(s1 + " " + s2 + " " + s3, "row 1 of 6 is missing");
  // Cut inside its last row (run 5 of 6): the row lacks fields and its line end.
  const std::string last = read(s3);
  std::ofstream(s3, std::ios::trunc) << last.substr(0, last.size() - 20);
  std::ofstream(s2, std::ios::trunc) << cut;
  refused(s1 + " " + s2 + " " + s3, "row 5 is cut short");
  // Cut just before its final line end: every field there, the line end missing.
  std::ofstream(s3, std::ios::trunc) << last.substr(0, last.size() - 1);
  refused(s1 + " " + s2 + " " + s3, "no line end");
}

TEST_F(Cli, AResetCountsEveryStepAndSaysTheClockStartedOver) {
  std::ofstream(path("reset.json")) << R"({"sim": {"duration": 2},
                                           "events": [{"t": 1.5, "reset": true}]})";
  const Result r = run("run --scenario " + path("reset.json") + " --csv " + path("r.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("20000 steps of 0.0001 s, t = 0 to 0.5 s since the last of 1 reset(s)"),
            std::string::npos)
      << r.err;
  const auto rec = nlohmann::json::parse(read(path("r.json")));
  EXPECT_EQ(rec["run"]["steps"], 20000);
  EXPECT_EQ(rec["run"]["resets"], 1);
  EXPECT_EQ(rec["run"]["t_end_s"], 0.5);
  // 2 s of simulation in the wall-clock time: the real-time factor counts all of it.
  EXPECT_NEAR(
      rec["run"]["real_time_factor"].get<double>() * rec["run"]["wall_clock_s"].get<double>(), 2.0,
      1e-9);
}

TEST_F(Cli, ARecordsEventsAreNeverDroppedInSilence) {
  // A run's record with a Kt change (and the scenario file it came from): `run` replays it;
  // `sweep` cannot and refuses it (exit 2,
  // nothing written), rather than sweeping the scenario without its event; `measure` probes the
  // scenario as it starts and says that the event is not replayed.
  std::ofstream(path("exp.json")) << R"({"sim": {"duration": 1},
                                         "events": [{"t": 0.5, "set": {"impedance.kt": 45}}]})";
  ASSERT_EQ(run("run -q --scenario " + path("exp.json") + " --csv " + path("r.csv")).code, 0);
  const Result s = run("sweep -q --scenario " + path("r.json") +
                       " --grid wall.ke=[1000,2000] --out " + path("s.csv"));
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("replays 1 event(s)"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(path("s.csv")));
  // The scenario file with the event, too: named as events, not as an unknown key.
  const Result f = run("sweep -q --scenario " + path("exp.json") +
                       " --grid wall.ke=[1000,2000] --out " + path("s.csv"));
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("this scenario replays 1 event(s)"), std::string::npos) << f.err;
  EXPECT_EQ(f.err.find("unknown key"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(path("s.csv")));
  const Result m = run("measure -q --scenario " + path("r.json") + " --sweep 1 --tail 0.5 --out " +
                       path("m.csv"));
  EXPECT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.err.find("its 1 event(s) are not replayed"), std::string::npos) << m.err;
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
      {"--grid wall.ke=1:2:3 --random 0", "--random: 0 is out of range: allowed 1 to 2^40"},
      {"--grid wall.ke=1:2:3 --jobs 0", "--jobs: 0 is out of range: allowed 1 to 2147483647"},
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
