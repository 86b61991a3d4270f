// Where an output goes: a new or existing regular file as it is, a symlink followed to its file
// (relative links from the link's folder), a FIFO or character device as a stream, a folder or
// a missing folder refused with the path and the reason.
#include "implab/output_target.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "temp_dir_test.h"

namespace implab {
namespace {

namespace fs = std::filesystem;

class OutputTargetTest : public test::TempDirTest {
 protected:
  std::string refusal(const std::string& p) {
    try {
      resolveOutputTarget(p);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(OutputTargetTest, RegularFilesNewOrExisting) {
  OutputTarget t = resolveOutputTarget(path("new.mp4"));
  EXPECT_EQ(t.path, path("new.mp4"));
  EXPECT_TRUE(t.regular);
  std::ofstream(path("old.mp4")) << "x";
  t = resolveOutputTarget(path("old.mp4"));
  EXPECT_EQ(t.path, path("old.mp4"));
  EXPECT_TRUE(t.regular);
}

TEST_F(OutputTargetTest, SymlinksAreFollowedToTheirFile) {
  fs::create_directories(dir_ / "real");
  fs::create_symlink("real/file.mp4", dir_ / "a.mp4");  // relative, dangling: the file is new
  fs::create_symlink(dir_ / "a.mp4", dir_ / "b.mp4");   // absolute, to a link
  const OutputTarget t = resolveOutputTarget(path("b.mp4"));
  EXPECT_EQ(fs::path(t.path).lexically_normal(), (dir_ / "real/file.mp4").lexically_normal());
  EXPECT_TRUE(t.regular);
  fs::create_symlink("loop2", dir_ / "loop1");
  fs::create_symlink("loop1", dir_ / "loop2");
  EXPECT_NE(refusal(path("loop1")), "");
}

TEST_F(OutputTargetTest, FifosAndCharacterDevicesAreStreams) {
  ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
  EXPECT_FALSE(resolveOutputTarget(path("pipe")).regular);
  EXPECT_FALSE(resolveOutputTarget("/dev/null").regular);
}

TEST_F(OutputTargetTest, FoldersAndMissingFoldersAreRefused) {
  fs::create_directories(dir_ / "d.mp4");
  EXPECT_EQ(refusal(path("d.mp4")), "cannot write '" + path("d.mp4") + "': it is a folder");
  EXPECT_EQ(refusal(path("no/x.mp4")), "cannot write '" + path("no/x.mp4") + "': the folder '" +
                                           path("no") + "' does not exist");
}

}  // namespace
}  // namespace implab
