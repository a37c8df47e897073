// The emulated controller of the galil-emu tests: the shipped wiring (configs/galil.yaml)
// and plant (configs/plant/kurmet.yaml), one TCP handle open, and small helpers.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "galil/data_record.hpp"
#include "galil/emu/emulated_controller.hpp"
#include "galil/galil_config.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::galil::emu::testing {

inline std::unique_ptr<EmulatedController> ShippedController() {
  const GalilConfig wiring = LoadGalilConfig(DefaultGalilConfigPath());
  const plant::PlantParameters plant = plant::LoadPlantParameters(plant::DefaultPlantConfigPath());
  return std::make_unique<EmulatedController>(wiring, plant);
}

/// A controller with one TCP handle (A) open: what a connected host sees.
struct Emulator {
  std::unique_ptr<EmulatedController> controller = ShippedController();
  int handle = *controller->OpenHandle(HandleKind::kTcp, "127.0.0.1", 50000, 23);

  std::string operator()(const std::string& line) { return controller->Execute(handle, line); }
  void Samples(int n) {
    for (int i = 0; i < n; ++i) controller->Sample();
  }
  DataRecord Record() const { return controller->Record(); }
  /// MG operand's value: the reply's number (galil.md §1.4 lenient reading).
  double Mg(const std::string& operand) {
    const std::string reply = (*this)("MG " + operand);
    EXPECT_GE(reply.size(), 3u) << operand << ": " << reply;
    EXPECT_EQ(reply.substr(reply.size() - 3), "\r\n:") << operand << ": " << reply;
    return std::stod(reply.substr(0, reply.size() - 3));
  }
};

}  // namespace kurmet::galil::emu::testing
