#include "tests/temporary_directory.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace kurmet::testing {
namespace {

/// The directories this process made; removed when the process exits. Only by the process
/// that made them: a forked child that exits must not remove its parent's.
class MadeDirectories {
 public:
  void Add(const std::filesystem::path& path) {
    std::lock_guard lock(mutex_);
    paths_.push_back(path);
  }
  ~MadeDirectories() {
    if (getpid() != owner_) return;
    for (const auto& path : paths_) {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> paths_;
  pid_t owner_ = getpid();
};

MadeDirectories& Made() {
  static MadeDirectories made;
  return made;
}

}  // namespace

std::filesystem::path MakeTemporaryDirectory(const std::string& stem) {
  std::string path = std::filesystem::temp_directory_path() / ("kurmet-" + stem + "-XXXXXX");
  if (mkdtemp(path.data()) == nullptr) {
    throw std::system_error(errno, std::generic_category(), "mkdtemp " + path);
  }
  Made().Add(path);
  return path;
}

}  // namespace kurmet::testing
