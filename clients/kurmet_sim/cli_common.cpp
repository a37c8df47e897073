#include "clients/kurmet_sim/cli_common.hpp"

#include "plant/plant_config.hpp"

namespace kurmet::sim_cli {

void PlantOptions::Add(CLI::App& app) {
  plant_path = plant::DefaultPlantConfigPath();
  app.add_option("--plant", plant_path, "Plant configuration (YAML)")->capture_default_str();
  app.add_option("--plant-set", plant_set,
                 "Override a plant parameter: dotted.key=value (repeatable)");
}

std::shared_ptr<const plant::PlantModel> PlantOptions::Load() const {
  return std::make_shared<const plant::PlantModel>(plant::LoadPlantModel(plant_path, plant_set));
}

}  // namespace kurmet::sim_cli
