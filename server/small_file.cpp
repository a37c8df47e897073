#include "server/small_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace kurmet::server {

std::string ReadSmallFile(const std::filesystem::path& path, std::size_t max_bytes,
                          const std::string& what) {
  const std::string named = what + " " + path.string();
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw std::runtime_error(named + ": is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(named + ": cannot be read (" + std::strerror(errno) + ")");
  std::string text;
  char buffer[4096];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      throw std::runtime_error(named + ": larger than " + std::to_string(max_bytes) + " bytes");
    }
  }
  if (in.bad()) throw std::runtime_error(named + ": cannot be read");
  return text;
}

}  // namespace kurmet::server
