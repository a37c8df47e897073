#include <unistd.h>

#include <atomic>
#include <string>

#include "tests/server/server_target.hpp"

namespace kurmet::testing {

std::filesystem::path MakeTemporaryDirectory(const std::string& stem) {
  static std::atomic<int> counter{0};
  const auto path =
      std::filesystem::temp_directory_path() /
      ("kurmet-test-" + stem + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

}  // namespace kurmet::testing
