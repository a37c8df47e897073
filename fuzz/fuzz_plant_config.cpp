// The plant configuration loader (plant/plant_config.hpp) on any text: it returns
// parameters or throws plant::ConfigError, and nothing else. An input that starts with '='
// is instead an override ("dotted.key=value", --plant-set, a job's plant_set) applied to
// the shipped configs/plant/kurmet.yaml.
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "plant/plant_config.hpp"

namespace {

const std::string& NominalYaml() {
  static const std::string text = [] {
    std::ifstream in(KURMET_SOURCE_DIR "/configs/plant/kurmet.yaml");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kurmet::plant;
  const std::string input(reinterpret_cast<const char*>(data), size);
  try {
    if (!input.empty() && input.front() == '=') {
      ParsePlantParameters(NominalYaml(), "kurmet.yaml", {input.substr(1)});
    } else {
      ParsePlantParameters(input, "fuzz");
    }
  } catch (const ConfigError&) {
  }
  return 0;
}
