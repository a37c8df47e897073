// One scalar plant parameter by its dotted config key ("usea.pretension_torque_nm"), for
// code that varies a parameter by name (the tuner's calibration). It walks the one list,
// VisitParameters, so a key reads and writes the same field the loader does.
#pragma once

#include <string>
#include <vector>

#include "plant/parameter_range.hpp"
#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

struct ScalarParameter {
  double* value;  // into the PlantParameters given
  Range range;    // the loader's allowed range
  const char* doc;
};

/// Throws std::invalid_argument naming the key when it is not a scalar parameter (an
/// integer, a 3-vector or no parameter at all).
ScalarParameter FindScalarParameter(PlantParameters& parameters, const std::string& key);

/// Every scalar parameter's key, in the config's order.
std::vector<std::string> ScalarParameterKeys();

}  // namespace kurmet::plant
