#include "implab/output_target.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace implab {

namespace {
constexpr int kMaxLinks = 40;  // as the kernel's own limit on a path's links (ELOOP)

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw std::runtime_error("cannot write '" + path + "': " + why);
}

std::string folderOf(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}
}  // namespace

OutputTarget resolveOutputTarget(const std::string& path) {
  std::string p = path;
  for (int links = 0; links <= kMaxLinks; ++links) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno != ENOENT) refuse(path, std::strerror(errno));
      // A new file: its folder must exist.
      const std::string folder = folderOf(p);
      struct stat fs {};
      if (::stat(folder.c_str(), &fs) != 0 || !S_ISDIR(fs.st_mode))
        refuse(path, "the folder '" + folder + "' does not exist");
      return {p, true};
    }
    if (S_ISLNK(st.st_mode)) {
      std::string target(size_t(st.st_size > 0 ? st.st_size : 4096) + 1, '\0');
      const ssize_t n = ::readlink(p.c_str(), target.data(), target.size());
      if (n <= 0) refuse(path, n < 0 ? std::strerror(errno) : "it is an empty link");
      target.resize(size_t(n));
      p = target.front() == '/' ? target : (std::filesystem::path(folderOf(p)) / target).string();
      continue;
    }
    if (S_ISDIR(st.st_mode)) refuse(path, "it is a folder");
    if (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)) return {p, false};
    if (S_ISREG(st.st_mode)) return {p, true};
    refuse(path, "it is neither a file, a FIFO nor a character device");
  }
  refuse(path, std::strerror(ELOOP));
}

}  // namespace implab
