#include "clients/common/plant_options.hpp"

#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::clients {

void PlantOptions::Add(CLI::App& app, const std::string& help_prefix) {
  app.add_option(
         "--config-dir", config_dir,
         help_prefix + "Directory of the configuration files " + plant::kConfigDirDefaultHelp)
      ->type_name("DIR");
  app.add_option("--plant", plant_path,
                 help_prefix +
                     "Plant configuration (YAML; default: plant/kurmet.yaml in the configs "
                     "directory)");
  app.add_option("--plant-set", plant_set,
                 help_prefix + "Override a plant parameter: dotted.key=value (repeatable)");
}

std::shared_ptr<const plant::PlantModel> PlantOptions::Load() const {
  const std::string path =
      plant_path.empty() ? plant::DefaultPlantConfigPath(config_dir) : plant_path;
  return std::make_shared<const plant::PlantModel>(plant::LoadPlantModel(path, plant_set));
}

}  // namespace kurmet::clients
