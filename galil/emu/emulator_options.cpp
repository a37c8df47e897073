#include "galil/emu/emulator_options.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace kurmet::galil::emu {
namespace {

/// TCP and UDP port numbers (0: a free one).
constexpr int kMaxPort = 65535;

}  // namespace

const char kEmulatorUsage[] =
    "usage: galil-emu --listen HOST:PORT [--plant FILE] [--plant-set key=value]...\n"
    "                 [--galil FILE] [--galil-set key=value]... [--speed X]\n"
    "                 [--rt-priority N] [--fragment-replies]\n"
    "An emulated Galil DMC-4040 with the KURMET plant behind it: TCP and UDP on PORT\n"
    "(0: a free one), printed as 'galil-emu listening on HOST:PORT'.\n"
    "  --listen HOST:PORT   IPv4 address and port (0-65535)\n"
    "  --plant FILE         plant configuration (default: the shipped plant/kurmet.yaml)\n"
    "  --plant-set k=v      override a plant key (repeatable)\n"
    "  --galil FILE         wiring (default: the shipped galil.yaml, as the link reads it)\n"
    "  --galil-set k=v      override a galil key (repeatable)\n"
    "  --speed X            emulated time per wall-clock time, X > 0 (default 1)\n"
    "  --rt-priority N      SCHED_FIFO priority of its threads, 0-99 (0: none; default 60;\n"
    "                       refused by the kernel, a warning)\n"
    "  --fragment-replies   write every reply in small random chunks\n";

Result<EmulatorOptions> ParseEmulatorOptions(const std::vector<std::string>& args) {
  using R = Result<EmulatorOptions>;
  EmulatorOptions o;
  bool have_listen = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--help" || flag == "-h") {
      o.help = true;
      return o;
    }
    if (flag == "--fragment-replies") {
      o.server.fragment_replies = true;
      continue;
    }
    const bool takes_value = flag == "--listen" || flag == "--plant" || flag == "--plant-set" ||
                             flag == "--galil" || flag == "--galil-set" || flag == "--speed" ||
                             flag == "--rt-priority";
    if (!takes_value) return R::Problem("unknown option '" + flag + "' (see --help)");
    if (i + 1 >= args.size()) return R::Problem(flag + ": missing its value");
    const std::string& value = args[++i];
    if (flag == "--listen") {
      const std::size_t colon = value.rfind(':');
      int port = -1;
      if (colon != std::string::npos) {
        const char* begin = value.data() + colon + 1;
        const char* end = value.data() + value.size();
        const auto [stop, error] = std::from_chars(begin, end, port);
        if (error != std::errc() || stop != end || begin == end) port = -1;
      }
      if (colon == std::string::npos || colon == 0 || port < 0 || port > kMaxPort) {
        return R::Problem("--listen: '" + value +
                          "' is not HOST:PORT with an IPv4 HOST and a PORT in [0, 65535]");
      }
      o.server.host = value.substr(0, colon);
      if (o.server.host == "localhost") o.server.host = "127.0.0.1";
      o.server.port = port;
      have_listen = true;
    } else if (flag == "--plant") {
      o.plant_file = value;
    } else if (flag == "--plant-set") {
      o.plant_overrides.push_back(value);
    } else if (flag == "--galil") {
      o.galil_file = value;
    } else if (flag == "--galil-set") {
      o.galil_overrides.push_back(value);
    } else if (flag == "--rt-priority") {
      char* end = nullptr;
      const long priority = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || priority < 0 || priority > 99) {
        return R::Problem("--rt-priority: '" + value + "' is not an integer in [0, 99]");
      }
      o.realtime_priority = static_cast<int>(priority);
    } else {
      char* end = nullptr;
      const double speed = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(speed) || speed <= 0) {
        return R::Problem("--speed: '" + value + "' is not a number in (0, inf)");
      }
      o.server.speed = speed;
    }
  }
  if (!have_listen) return R::Problem("--listen HOST:PORT is required (e.g. 127.0.0.1:0)");
  return o;
}

}  // namespace kurmet::galil::emu
