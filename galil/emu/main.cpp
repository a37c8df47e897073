// galil-emu: the emulated DMC-4040 with the KURMET plant behind it, on TCP and UDP
// (galil/emu/emulator_server.hpp). Prints "galil-emu listening on HOST:PORT" once it
// listens; SIGINT / SIGTERM turn the motors off and end it. Bad options or configuration:
// a message naming the option or key, exit status 2.
#include <sched.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "galil/emu/emulated_controller.hpp"
#include "galil/emu/emulated_plant.hpp"
#include "galil/emu/emulator_options.hpp"
#include "galil/emu/emulator_server.hpp"
#include "galil/galil_config.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"

namespace {

/// The exit status of a bad command line or configuration.
constexpr int kUsageExit = 2;

kurmet::galil::emu::EmulatorServer* g_server = nullptr;

void OnSignal(int) {
  if (g_server != nullptr) g_server->RequestStop();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace kurmet;
  const auto options =
      galil::emu::ParseEmulatorOptions(std::vector<std::string>(argv + 1, argv + argc));
  if (!options.ok()) {
    std::cerr << "galil-emu: " << options.problem() << "\n";
    return kUsageExit;
  }
  const galil::emu::EmulatorOptions& o = options.value();
  if (o.help) {
    std::cout << galil::emu::kEmulatorUsage;
    return 0;
  }
  std::unique_ptr<galil::emu::EmulatedController> controller;
  try {
    const galil::GalilConfig wiring =
        galil::LoadGalilConfig(o.galil_file.empty() ? galil::DefaultGalilConfigPath()
                                                    : std::filesystem::path(o.galil_file),
                               o.galil_overrides);
    // The plant's tick and servo period are the controller's sample (TM at power-up).
    std::vector<std::string> plant_overrides = o.plant_overrides;
    for (const std::string& s : galil::emu::SamplePeriodOverrides(
             galil::emu::SampleSecondsForTm(galil::emu::kPowerUpSampleTm))) {
      plant_overrides.push_back(s);
    }
    const plant::PlantParameters parameters = plant::LoadPlantParameters(
        o.plant_file.empty() ? plant::DefaultPlantConfigPath() : o.plant_file, plant_overrides);
    controller = std::make_unique<galil::emu::EmulatedController>(wiring, parameters);
  } catch (const std::exception& e) {
    std::cerr << "galil-emu: " << e.what() << "\n";
    return kUsageExit;
  }
  if (o.realtime_priority > 0) {
    // Before the server starts its threads: they inherit the policy.
    sched_param param{};
    param.sched_priority = o.realtime_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      std::cerr << "galil-emu: warning: SCHED_FIFO priority " << o.realtime_priority << " refused ("
                << std::strerror(errno) << "); samples may come late when the host is loaded\n";
    }
  }
  try {
    galil::emu::EmulatorServer server(*controller, o.server);
    g_server = &server;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    std::signal(SIGPIPE, SIG_IGN);
    std::cout << "galil-emu listening on " << o.server.host << ":" << server.port() << std::endl;
    server.Run();
    g_server = nullptr;
  } catch (const std::exception& e) {
    std::cerr << "galil-emu: " << e.what() << "\n";
    return kUsageExit;
  }
  return 0;
}
