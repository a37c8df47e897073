#include "clients/common/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace kurmet::clients {
namespace {

constexpr const char* kScript = "plot.gp";
constexpr const char* kLog = "gnuplot.log";
constexpr const char* kPng = "plot.png";

std::filesystem::path MakeTemporaryDirectory() {
  std::string pattern = (std::filesystem::temp_directory_path() / "kurmet-plot-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) {
    throw PlotError("cannot create a temporary directory for gnuplot: " +
                    std::string(std::strerror(errno)));
  }
  return pattern;
}

void WriteFile(const std::filesystem::path& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary);
  out << contents;
  if (!out.flush()) throw PlotError("cannot write " + path.string());
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The exit status of gnuplot run on the script, its output going to the log. -1 with errno
// ENOENT: no gnuplot on PATH.
int RunGnuplot(const std::filesystem::path& dir) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  const std::string log = (dir / kLog).string();
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const std::string script = (dir / kScript).string();
  std::string program = "gnuplot";
  std::vector<char*> argv = {program.data(), const_cast<char*>(script.c_str()), nullptr};
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    errno = spawned;
    return -1;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool IsPng(const std::filesystem::path& path) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  return in.read(head, sizeof head) && std::memcmp(head, kSignature, sizeof head) == 0;
}

}  // namespace

std::string GnuplotQuoted(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

void PlotPng(const GnuplotPlot& plot, const std::filesystem::path& png_path) {
  const std::filesystem::path dir = MakeTemporaryDirectory();
  const auto fail = [&](const std::string& what, bool keep) {
    std::error_code ignored;
    if (!keep) std::filesystem::remove_all(dir, ignored);
    throw PlotError(what + (keep ? " (its files are kept in " + dir.string() + ")" : ""));
  };
  for (const GnuplotFile& f : plot.data) {
    if (f.name.empty() || f.name.find('/') != std::string::npos) {
      fail("plot data file name must be a plain file name: \"" + f.name + "\"", false);
    }
    WriteFile(dir / f.name, f.contents);
  }
  const std::string size = std::to_string(plot.width_px) + "," + std::to_string(plot.height_px);
  WriteFile(dir / kScript, "cd " + GnuplotQuoted(dir.string()) +
                               "\n"
                               "set encoding utf8\n"
                               "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
                               "  set terminal pngcairo size " +
                               size +
                               " enhanced font 'Sans,11'\n"
                               "} else {\n"
                               "  set terminal png size " +
                               size +
                               " enhanced\n"
                               "}\n"
                               "set output '" +
                               kPng + "'\n" + plot.script + "\nunset output\n");
  const int status = RunGnuplot(dir);
  if (status < 0 && errno == ENOENT) {
    fail(
        "gnuplot is not installed (no gnuplot on PATH): install Debian's gnuplot-nox "
        "(scripts/install-deps)",
        false);
  }
  if (status < 0) fail("cannot run gnuplot: " + std::string(std::strerror(errno)), false);
  if (status != 0) {
    fail("gnuplot failed (exit " + std::to_string(status) + "): " + ReadFile(dir / kLog), true);
  }
  if (!IsPng(dir / kPng)) fail("gnuplot wrote no PNG", true);
  std::error_code error;
  std::filesystem::rename(dir / kPng, png_path, error);
  if (error) {  // another file system: copy
    error.clear();
    std::filesystem::copy_file(dir / kPng, png_path,
                               std::filesystem::copy_options::overwrite_existing, error);
  }
  if (error) fail("cannot write " + png_path.string() + ": " + error.message(), false);
  std::filesystem::remove_all(dir, error);
}

std::optional<std::string> PlotPngForOption(const GnuplotPlot& plot,
                                            const std::filesystem::path& png_path) {
  try {
    PlotPng(plot, png_path);
  } catch (const PlotError& e) {
    return std::string("--plot: ") + e.what();
  }
  return std::nullopt;
}

}  // namespace kurmet::clients
