// Telemetry samples as CSV: `kurmetctl drop --csv` writes exactly the columns of
// `kurmet-sim drop --csv` (plant::WriteCsvRow); `kurmetctl telemetry` adds the sequence and
// whether the motors hold in front of them.
#pragma once

#include <ostream>

#include "kurmet/v1/robot_service.pb.h"
#include "plant/plant_sample.hpp"

namespace kurmet::ctl {

/// Fields the sample does not carry (a sensors sample) are 0.
plant::PlantSample ToPlantSample(const v1::TelemetrySample& sample);

void WriteTelemetryCsvHeader(std::ostream& out);
void WriteTelemetryCsvRow(std::ostream& out, const v1::TelemetrySample& sample);

}  // namespace kurmet::ctl
