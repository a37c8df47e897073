// Reading the small files kurmetd is given at start-up (its TLS certificate and key, its
// token), with an error that names the file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace kurmet::server {

/// The whole file. Throws std::runtime_error "WHAT PATH: why" if it cannot be read or is
/// larger than max_bytes.
std::string ReadSmallFile(const std::filesystem::path& path, std::size_t max_bytes,
                          const std::string& what);

}  // namespace kurmet::server
