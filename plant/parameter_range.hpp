// The allowed range of a configuration number and the 3-vector parameter type, shared by
// the parameter structs and the configuration reader (plant/yaml_fields.hpp).
#pragma once

#include <array>

namespace kurmet::plant {

/// Allowed closed range of a scalar parameter.
struct Range {
  double min;
  double max;
};

using Vec3Param = std::array<double, 3>;

}  // namespace kurmet::plant
