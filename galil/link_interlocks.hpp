// The host's interlocks, checked on every data record while a sequence runs (issue 12's
// safety): a joint beyond its hard stop, a motor faster than it can turn, a commanded
// current beyond the amplifier's rating. Each means a sensor, a wire or the controller's
// settings are wrong, not a hard hop: the controllers report joint-limit contact and
// current saturation per hop, and those stay far inside these limits.
#pragma once

#include <string>

#include "galil/data_record.hpp"
#include "galil/galil_config.hpp"
#include "plant/plant_parameters.hpp"

namespace kurmet::galil {

struct InterlockLimits {
  /// Per joint (right hip, right knee, left hip, left knee): the hard stops widened by
  /// link.joint_limit_margin_rad.
  std::array<double, 4> joint_min_rad{}, joint_max_rad{};
  /// Motor side: link.motor_overspeed_factor times the no-load speed at the supply voltage,
  /// V / k_b. A motor cannot turn faster on its own power, and the springs drive it only a
  /// few per cent past that in a thrust; much faster is an encoder fault or a runaway.
  double max_motor_speed_rad_s = 0;
  /// The amplifier's peak current (Table A.8): the Galil's TK keeps the command below it.
  double max_current_a = 0;
  /// Amperes per volt of the Galil's command: the amplifier's peak current at full scale
  /// (10 V), as configs/galil.yaml's servo gains assume.
  double amplifier_a_per_v = 0;
};

InterlockLimits MakeInterlockLimits(const plant::PlantParameters& host, const GalilConfig& config);

/// The first limit the record breaks, naming the joint or motor, its value and the limit;
/// empty when none is.
std::string CheckInterlocks(const DataRecord& record, const GalilConfig& config,
                            const InterlockLimits& limits);

}  // namespace kurmet::galil
