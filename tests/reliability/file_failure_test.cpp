// Files are complete or absent: a write that fails part-way (here a real EFBIG from the kernel,
// as a full disk gives, by lowering RLIMIT_FSIZE in a child process) leaves no file and no
// temporary behind, and an earlier file at the path stays as it was.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "implab/atomic_file.h"
#include "temp_dir_test.h"

namespace implab {
namespace {

namespace fs = std::filesystem;

class FileFailure : public test::TempDirTest {
 protected:
  size_t entries() const { return size_t(std::distance(fs::directory_iterator(dir_), {})); }
};

// Runs f in a child whose files may not exceed `limit` bytes; returns the child's exit code.
int inChildWithFileLimit(rlim_t limit, const std::function<int()>& f) {
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);  // so the write fails with EFBIG instead of killing the process
    rlimit lim{limit, limit};
    setrlimit(RLIMIT_FSIZE, &lim);
    _exit(f());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

TEST_F(FileFailure, WriteThatRunsOutOfSpaceLeavesNothing) {
  const std::string path = (dir_ / "big.csv").string();
  const int code = inChildWithFileLimit(4096, [&] {
    try {
      AtomicFile f(path);
      const std::string chunk(1 << 16, 'x');
      for (int i = 0; i < 4; ++i) f.write(chunk);
      f.commit();
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      return msg.find("cannot write '" + path + "'") != std::string::npos ? 0 : 2;
    }
    return 1;  // it should not have succeeded
  });
  EXPECT_EQ(code, 0);
  EXPECT_EQ(entries(), 0u) << "no file and no temporary left behind";
}

TEST_F(FileFailure, AFailedReplacementKeepsTheOldFile) {
  const std::string path = (dir_ / "scenario.json").string();
  writeFileAtomically(path, "{\"old\": true}\n");
  const int code = inChildWithFileLimit(100, [&] {
    try {
      writeFileAtomically(path, std::string(10000, ' '));
    } catch (const std::runtime_error&) {
      return 0;
    }
    return 1;
  });
  EXPECT_EQ(code, 0);
  EXPECT_EQ(read(path), "{\"old\": true}\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(FileFailure, UnwritableFolderIsAClearError) {
  try {
    AtomicFile f("/proc/implab-cannot-write-here.csv");
    FAIL() << "created a file in /proc";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '/proc/implab-cannot-write-here.csv'"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(FileFailure, CommittedFileHasTheUsualPermissions) {
  const fs::path p = dir_ / "out.csv";
  writeFileAtomically(p.string(), "a\n");
  const auto perms = fs::status(p).permissions();
  EXPECT_NE(perms & fs::perms::owner_read, fs::perms::none);
  EXPECT_NE(perms & fs::perms::others_read, fs::perms::none);  // not mkstemp's 0600
}

}  // namespace
}  // namespace implab
