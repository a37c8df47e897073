#include "clients/kurmet_sim/cli_common.hpp"

#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::sim_cli {

void PlantOptions::Add(CLI::App& app) {
  app.add_option(
         "--config-dir", config_dir,
         std::string("Directory of the configuration files ") + plant::kConfigDirDefaultHelp)
      ->type_name("DIR");
  app.add_option("--plant", plant_path,
                 "Plant configuration (YAML; default: plant/kurmet.yaml in the configs directory)");
  app.add_option("--plant-set", plant_set,
                 "Override a plant parameter: dotted.key=value (repeatable)");
}

std::shared_ptr<const plant::PlantModel> PlantOptions::Load() const {
  const std::string path =
      plant_path.empty() ? plant::DefaultPlantConfigPath(config_dir) : plant_path;
  return std::make_shared<const plant::PlantModel>(plant::LoadPlantModel(path, plant_set));
}

}  // namespace kurmet::sim_cli
