#include "tests/server/kurmetd_process.hpp"

namespace kurmet::testing {
namespace {

std::vector<std::string> KurmetdArgs(const std::vector<std::string>& args) {
  std::vector<std::string> all{"--listen", "127.0.0.1:0"};
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

}  // namespace

KurmetdProcess::KurmetdProcess(const std::vector<std::string>& args)
    : ListeningProcess(KURMET_KURMETD_PATH, KurmetdArgs(args), kKurmetdStartTimeout) {}

}  // namespace kurmet::testing
