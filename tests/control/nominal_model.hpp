// The nominal plant of configs/plant/kurmet.yaml, shared by the control tests.
#pragma once

#include <memory>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::control::testing {

inline std::shared_ptr<const plant::PlantModel> NominalModel() {
  return std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
}

}  // namespace kurmet::control::testing
