// Editing the plant file by key: the nominal file's values replaced where the loader reads
// them (nested keys, vectors), comments kept, a key given twice taking its later value, and a
// key the file does not hold refused naming it; a parameter found by key is the loader's field.
#include "plant/plant_yaml_edit.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "plant/config_location.hpp"
#include "plant/parameter_access.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

std::string NominalPlantText() {
  std::ifstream in(DefaultPlantConfigPath());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(PlantYamlEdit, ValuesLandWhereTheLoaderReadsThemAndCommentsStay) {
  const std::string text = NominalPlantText();
  const std::string edited =
      EditPlantYaml(text, "edited",
                    {{"usea.pretension_torque_nm", YamlNumber(2.4000000000000004)},
                     {"boom.boom2.mass_kg", "1.25"},
                     {"legs.shank.com_m", "[0.1, 0.0, 0.0]"},
                     {"ground.kinetic_friction", "0.2"},
                     {"ground.kinetic_friction", "0.25"}});  // the later one wins
  const PlantParameters p = ParsePlantParameters(edited, "edited");
  EXPECT_EQ(p.usea.pretension_torque_nm, 2.4000000000000004);  // the shortest text, exact
  EXPECT_EQ(p.boom.boom2.mass_kg, 1.25);
  EXPECT_EQ(p.legs.shank.com_m[0], 0.1);
  EXPECT_EQ(p.ground.kinetic_friction, 0.25);
  // Everything else as it was, comments included.
  const PlantParameters nominal = ParsePlantParameters(text, "nominal");
  EXPECT_EQ(p.usea.spring_stiffness_nm_rad, nominal.usea.spring_stiffness_nm_rad);
  EXPECT_NE(edited.find("# tau_p, Table A.7"), std::string::npos);
  EXPECT_EQ(std::count(edited.begin(), edited.end(), '\n'),
            std::count(text.begin(), text.end(), '\n'));
}

TEST(PlantYamlEdit, AKeyTheFileDoesNotHoldOrAValueThatDoesNotLoadIsRefused) {
  const std::string text = NominalPlantText();
  try {
    EditPlantYaml(text, "edited", {{"ground.friction", "0.3"}});
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no entry 'ground.friction'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(EditPlantYaml(text, "edited", {{"ground.kinetic_friction", "-1"}}), ConfigError);
  EXPECT_EQ(YamlNumber(2.0), "2.0");
  EXPECT_EQ(YamlNumber(0.1), "0.1");
}

TEST(ParameterAccess, AKeyFindsTheLoadersFieldAndItsRange) {
  PlantParameters p = LoadPlantParameters(DefaultPlantConfigPath());
  const ScalarParameter tau = FindScalarParameter(p, "usea.pretension_torque_nm");
  EXPECT_EQ(tau.value, &p.usea.pretension_torque_nm);
  EXPECT_LT(tau.range.min, tau.range.max);
  EXPECT_THROW(FindScalarParameter(p, "foot.contact_points"), std::invalid_argument);  // an int
  EXPECT_THROW(FindScalarParameter(p, "legs.shank.com_m"), std::invalid_argument);     // a vector
  EXPECT_THROW(FindScalarParameter(p, "usea"), std::invalid_argument);
  const std::vector<std::string> keys = ScalarParameterKeys();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "ground.kinetic_friction"), keys.end());
}

}  // namespace
}  // namespace kurmet::plant
