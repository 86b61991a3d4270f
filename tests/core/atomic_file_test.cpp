// The one output writer on every kind of target: a new or regular file is replaced atomically, a
// link is followed and stays a link, a FIFO or a character device is written in place and keeps
// its kind, a directory or a missing folder is refused with nothing created. Every target is made
// by the test in its own temporary folder; the machine's own /dev is never touched.
#include "implab/atomic_file.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <thread>

#include "temp_dir_test.h"

namespace implab {
namespace {

namespace fs = std::filesystem;

// More than a pipe's 64 KiB buffer and more than one of the writer's blocks, so a FIFO or a
// terminal only takes it all if the writer streams while the reader reads.
std::string payload() {
  std::string s;
  for (int i = 0; s.size() < 300000; ++i) s += "row " + std::to_string(i) + ",0.25,-1e-07\n";
  return s;
}

// Reads `fd` until end of file, or until `want` bytes when want > 0.
std::string readAll(int fd, size_t want = 0) {
  std::string out;
  char buf[8192];
  while (want == 0 || out.size() < want) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  return out;
}

class OutputTargets : public test::TempDirTest {
 protected:
  std::vector<std::string> entries(const fs::path& folder) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::string errorOf(const std::string& p) {
    try {
      writeFileAtomically(p, "data\n");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(OutputTargets, NewAndRegularFilesAreReplacedWhole) {
  const std::string p = path("out.csv");
  EXPECT_EQ(resolveOutputTarget(p).kind, TargetKind::kFile);  // not there yet
  writeFileAtomically(p, "first\n");
  EXPECT_EQ(resolveOutputTarget(p).kind, TargetKind::kFile);
  ::chmod(p.c_str(), 0640);
  writeFileAtomically(p, "second\n");
  EXPECT_EQ(read(p), "second\n");
  EXPECT_EQ(fs::status(p).permissions(), fs::perms(0640)) << "a replaced file keeps its mode";
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"out.csv"});
}

TEST_F(OutputTargets, FifoReceivesTheBytesAndStaysAFifo) {
  const std::string p = path("rows.csv");
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0) << std::strerror(errno);
  EXPECT_EQ(resolveOutputTarget(p).kind, TargetKind::kSpecial);
  std::string got;
  std::thread reader([&] {
    const int fd = ::open(p.c_str(), O_RDONLY);
    if (fd < 0) return;
    got = readAll(fd);
    ::close(fd);
  });
  const std::string data = payload();
  try {
    AtomicFile f(p);  // blocks until the reader has opened its end, as `>` does
    EXPECT_FALSE(f.isFile());
    f.write(data);
    f.commit();
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
    ::close(::open(p.c_str(), O_WRONLY | O_NONBLOCK));  // lets the reader see the end
  }
  reader.join();
  EXPECT_EQ(got.size(), data.size());
  EXPECT_TRUE(got == data);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(p)));
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"rows.csv"}) << "no temporary, no rename";
}

TEST_F(OutputTargets, SymlinkIntoAnotherFolderStaysALinkAndItsTargetGetsTheBytes) {
  fs::create_directories(dir_ / "here");
  fs::create_directories(dir_ / "data");
  writeFileAtomically(path("data/run.csv"), "old\n");
  const fs::path link = dir_ / "here" / "run.csv";
  fs::create_symlink("../data/run.csv", link);  // relative to the link's own folder
  EXPECT_EQ(resolveOutputTarget(link).resolved, (dir_ / "here" / "../data/run.csv").string());
  writeFileAtomically(link, "new\n");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link), "../data/run.csv");
  EXPECT_EQ(read(dir_ / "data" / "run.csv"), "new\n");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir_ / "data" / "run.csv")));
  EXPECT_EQ(entries(dir_ / "here"), std::vector<std::string>{"run.csv"});
  EXPECT_EQ(entries(dir_ / "data"), std::vector<std::string>{"run.csv"}) << "temporary gone";
}

TEST_F(OutputTargets, AChainOfLinksIsFollowedToTheEnd) {
  fs::create_directories(dir_ / "a");
  fs::create_directories(dir_ / "b");
  const fs::path target = dir_ / "b" / "final.json";
  writeFileAtomically(target, "{}\n");
  fs::create_symlink(target, dir_ / "a" / "middle.json");    // absolute
  fs::create_symlink("a/middle.json", dir_ / "first.json");  // relative
  writeFileAtomically(path("first.json"), "{\"x\": 1}\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "first.json"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "a" / "middle.json"));
  EXPECT_EQ(read(target), "{\"x\": 1}\n");
  EXPECT_EQ(entries(dir_ / "b"), std::vector<std::string>{"final.json"});
}

TEST_F(OutputTargets, ADanglingLinkGetsItsTargetCreated) {
  fs::create_directories(dir_ / "out");
  fs::create_symlink("out/new.csv", dir_ / "link.csv");
  writeFileAtomically(path("link.csv"), "a,b\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(read(dir_ / "out" / "new.csv"), "a,b\n");
}

TEST_F(OutputTargets, DirectoriesMissingFoldersAndLoopsAreRefusedWithNothingCreated) {
  fs::create_directories(dir_ / "sub");
  std::string e = errorOf(path("sub"));
  EXPECT_NE(e.find("cannot write '" + path("sub") + "'"), std::string::npos) << e;
  EXPECT_NE(e.find(std::strerror(EISDIR)), std::string::npos) << e;
  fs::create_symlink("sub", dir_ / "to-dir");
  e = errorOf(path("to-dir"));
  EXPECT_NE(e.find(std::strerror(EISDIR)), std::string::npos) << e;

  e = errorOf(path("missing/out.csv"));
  EXPECT_NE(e.find("cannot write '" + path("missing/out.csv") + "'"), std::string::npos) << e;
  EXPECT_NE(e.find("the folder '" + path("missing") + "' does not exist"), std::string::npos) << e;
  fs::create_symlink("nowhere/x.csv", dir_ / "dangling-into-nothing");
  e = errorOf(path("dangling-into-nothing"));
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;

  fs::create_symlink("loop-b", dir_ / "loop-a");
  fs::create_symlink("loop-a", dir_ / "loop-b");
  e = errorOf(path("loop-a"));
  EXPECT_NE(e.find("cannot write '" + path("loop-a") + "'"), std::string::npos) << e;

  EXPECT_NE(errorOf("").find("the path is empty"), std::string::npos);
  EXPECT_EQ(entries(dir_), (std::vector<std::string>{"dangling-into-nothing", "loop-a", "loop-b",
                                                     "sub", "to-dir"}));
  EXPECT_TRUE(fs::is_empty(dir_ / "sub"));
}

// /proc/self/fd/N (where /dev/stdout leads): the descriptor itself, with its offset and O_APPEND,
// whether it is a pipe or a file the shell opened with `>>`, which must not be replaced.
TEST_F(OutputTargets, DescriptorsOfTheProcessAreWrittenInPlace) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string pipe_path = "/proc/self/fd/" + std::to_string(fds[1]);
  EXPECT_EQ(resolveOutputTarget(pipe_path).kind, TargetKind::kSpecial);
  writeFileAtomically(pipe_path, "through the pipe\n");  // less than the pipe's buffer
  ::close(fds[1]);
  EXPECT_EQ(readAll(fds[0]), "through the pipe\n");
  ::close(fds[0]);

  const std::string log = path("log.txt");
  writeFileAtomically(log, "old\n");
  struct stat before {};
  ASSERT_EQ(::stat(log.c_str(), &before), 0);
  const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(fd, 0);
  writeFileAtomically("/proc/self/fd/" + std::to_string(fd), "appended\n");
  ::close(fd);
  EXPECT_EQ(read(log), "old\nappended\n");
  struct stat after {};
  ASSERT_EQ(::stat(log.c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, before.st_ino) << "the file the descriptor holds, not a replacement";
}

// A node with the major and minor numbers of the null device (1, 3), made in our own folder: it
// swallows the bytes, and must stay a character device with nothing created beside it.
TEST_F(OutputTargets, CharacterDeviceIsWrittenInPlaceAndKeepsItsKind) {
  if (::geteuid() != 0) GTEST_SKIP() << "making a device node with mknod(2) needs root";
  const std::string p = path("null");
  if (::mknod(p.c_str(), S_IFCHR | 0600, makedev(1, 3)) != 0)
    GTEST_SKIP() << "mknod(2) refused here (" << std::strerror(errno) << ")";
  EXPECT_EQ(resolveOutputTarget(p).kind, TargetKind::kSpecial);
  writeFileAtomically(p, payload());
  struct stat st {};
  ASSERT_EQ(::lstat(p.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(st.st_rdev, makedev(1, 3));
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"null"});
  // Through a link as well: the link stays, the device stays.
  fs::create_symlink("null", dir_ / "via-link");
  writeFileAtomically(path("via-link"), "x\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "via-link"));
  ASSERT_EQ(::lstat(p.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

// sameFile: one file however it is spelt; never a stream, a device or a directory.
TEST_F(OutputTargets, SameFileSeesThroughSpellingsAndLinks) {
  const std::string a = path("a.csv");
  const std::string spelt = dir_.string() + "/sub/../a.csv";
  std::filesystem::create_directory(path("sub"));
  // Not there yet: by their absolute paths.
  EXPECT_TRUE(sameFile(a, spelt));
  EXPECT_FALSE(sameFile(a, path("b.csv")));
  writeFileAtomically(a, "x\n");
  EXPECT_TRUE(sameFile(a, spelt));
  std::filesystem::create_symlink(a, path("sub/link.csv"));
  EXPECT_TRUE(sameFile(path("sub/link.csv"), a));
  std::filesystem::create_hard_link(a, path("hard.csv"));
  EXPECT_TRUE(sameFile(path("hard.csv"), a));
  writeFileAtomically(path("b.csv"), "x\n");  // the same bytes, another file
  EXPECT_FALSE(sameFile(a, path("b.csv")));
  EXPECT_FALSE(sameFile("-", "-"));
  EXPECT_FALSE(sameFile("", ""));
  EXPECT_FALSE(sameFile("/dev/null", "/dev/null"));
  EXPECT_FALSE(sameFile(path("sub"), path("sub")));
  // refuseSameFiles names the output, the input and the remedy.
  try {
    refuseSameFiles({{a, "--scenario"}}, {{path("c.csv"), "--csv"}, {spelt, "--json"}});
    ADD_FAILURE() << "not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--json '" + spelt + "' is the file of --scenario '" + a +
                                         "': writing it would replace it; give --json another "
                                         "file");
  }
  EXPECT_THROW(refuseSameFiles({}, {{path("c.csv"), "--csv"}, {path("c.csv"), "--json"}}),
               std::invalid_argument);
  EXPECT_NO_THROW(
      refuseSameFiles({{a, "--scenario"}}, {{path("c.csv"), "--csv"}, {"-", "--json"}}));
}

}  // namespace
}  // namespace implab
