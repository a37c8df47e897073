// A bounded fuzz run of one libFuzzer target (fuzz/) without libFuzzer, for the test
// suite's own compilers and sanitizers: every input of the given files and directories (the
// shipped files the parser reads and the kept corpus, fuzz/corpus/, where each input that
// once broke a parser stays), then random mutations of them (bit flips, byte changes,
// insertions, deletions, splices) until the time or the count runs out. Not coverage
// guided: scripts/fuzz-smoke runs the real libFuzzer; this keeps every parser's contract
// checked under ASan and UBSan in every CI run. A broken contract aborts the target, so a
// failing input makes this program die; the run is deterministic, and the message before
// each batch names the iteration to replay (--from N).
//
//   fuzz_replay_NAME [--seconds S] [--max-runs N] [--from N] PATH...
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

/// libFuzzer's default -max_len is near this; scripts/fuzz-smoke uses 8192.
constexpr std::size_t kMaxInputBytes = 8192;
/// A fixed seed: a failing run is the same run again.
constexpr std::uint64_t kSeed = 20261221;
constexpr long kReportEvery = 10000;

std::vector<std::uint8_t> ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void Run(const std::vector<std::uint8_t>& input) {
  LLVMFuzzerTestOneInput(input.data(), input.size());
}

std::vector<std::uint8_t> Mutate(std::vector<std::uint8_t> input,
                                 const std::vector<std::vector<std::uint8_t>>& seeds,
                                 std::mt19937_64& random) {
  auto pick = [&](std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(random);
  };
  // Bytes the parsers treat specially: separators, terminators, digits, signs.
  static constexpr char kInteresting[] = ":?\r\n,;{}[]\"-+.e0123456789 \t#\\\x80\xff";
  const int mutations = 1 + static_cast<int>(pick(4));
  for (int m = 0; m < mutations; ++m) {
    switch (pick(6)) {
      case 0:
        if (!input.empty()) input[pick(input.size())] ^= static_cast<std::uint8_t>(1u << pick(8));
        break;
      case 1:
        if (!input.empty()) input[pick(input.size())] = static_cast<std::uint8_t>(random());
        break;
      case 2:
        input.insert(input.begin() + static_cast<long>(pick(input.size() + 1)),
                     static_cast<std::uint8_t>(kInteresting[pick(sizeof kInteresting - 1)]));
        break;
      case 3:
        if (!input.empty()) {
          const std::size_t at = pick(input.size());
          const std::size_t n = std::min(input.size() - at, 1 + pick(16));
          input.erase(input.begin() + static_cast<long>(at),
                      input.begin() + static_cast<long>(at + n));
        }
        break;
      case 4: {  // a piece of another seed
        const std::vector<std::uint8_t>& other = seeds[pick(seeds.size())];
        if (other.empty()) break;
        const std::size_t from = pick(other.size());
        const std::size_t n = std::min(other.size() - from, 1 + pick(64));
        input.insert(input.begin() + static_cast<long>(pick(input.size() + 1)),
                     other.begin() + static_cast<long>(from),
                     other.begin() + static_cast<long>(from + n));
        break;
      }
      default:  // repeat a piece (long numbers, deep nesting)
        if (!input.empty()) {
          const std::size_t at = pick(input.size());
          const std::size_t n = std::min(input.size() - at, 1 + pick(8));
          const std::vector<std::uint8_t> piece(input.begin() + static_cast<long>(at),
                                                input.begin() + static_cast<long>(at + n));
          for (std::size_t k = pick(32); k > 0; --k) {
            input.insert(input.begin() + static_cast<long>(at), piece.begin(), piece.end());
          }
        }
    }
  }
  if (input.size() > kMaxInputBytes) input.resize(kMaxInputBytes);
  return input;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5;
  long max_runs = 1'000'000;
  long from = 0;
  std::vector<std::filesystem::path> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--seconds" || a == "--max-runs" || a == "--from") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--seconds") seconds = std::atof(v.c_str());
      if (a == "--max-runs") max_runs = std::atol(v.c_str());
      if (a == "--from") from = std::atol(v.c_str());
    } else {
      paths.emplace_back(a);
    }
  }
  std::vector<std::vector<std::uint8_t>> seeds;
  for (const auto& path : paths) {
    if (std::filesystem::is_directory(path)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(path)) {
        if (entry.is_regular_file()) seeds.push_back(ReadFile(entry.path()));
      }
    } else if (std::filesystem::exists(path)) {
      seeds.push_back(ReadFile(path));
    }
  }
  seeds.push_back({});  // the empty input
  for (const auto& seed : seeds) Run(seed);
  std::printf("replayed %zu seed inputs\n", seeds.size());

  std::mt19937_64 random(kSeed);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  long runs = 0;
  for (; runs < max_runs && std::chrono::steady_clock::now() < end; ++runs) {
    if (runs % kReportEvery == 0) {
      std::printf("iteration %ld (replay from here: --from %ld)\n", runs, runs);
      std::fflush(stdout);
    }
    const std::size_t which =
        std::uniform_int_distribution<std::size_t>(0, seeds.size() - 1)(random);
    const std::vector<std::uint8_t> input = Mutate(seeds[which], seeds, random);
    if (runs >= from) Run(input);
  }
  std::printf("%ld mutated inputs run, no contract broken\n", runs);
  return 0;
}
