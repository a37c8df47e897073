// The directories tests write into (stores, data directories, logs of started programs): new
// and empty under the system's temporary directory, and removed with everything in them when
// the test program exits, so that runs leave nothing behind in /tmp. A test program that
// crashes leaves its directories for a post-mortem.
#pragma once

#include <filesystem>
#include <string>

namespace kurmet::testing {

/// A new empty directory <temp>/kurmet-<stem>-XXXXXX, removed at the program's exit.
std::filesystem::path MakeTemporaryDirectory(const std::string& stem);

}  // namespace kurmet::testing
