// A real kurmetd started for a test: on 127.0.0.1 port 0 (the kernel picks a free port,
// which kurmetd prints), stopped with SIGTERM; its exit status is checked.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "tests/listening_process.hpp"

namespace kurmet::testing {

// kurmetd under ASan needs a few seconds to start on a loaded 2-core machine.
inline constexpr auto kKurmetdStartTimeout = std::chrono::seconds(60);

class KurmetdProcess : public ListeningProcess {
 public:
  /// Starts kurmetd with these extra arguments and waits until it listens. Throws
  /// std::runtime_error (with kurmetd's stderr) if it does not.
  explicit KurmetdProcess(const std::vector<std::string>& args);
};

}  // namespace kurmet::testing
