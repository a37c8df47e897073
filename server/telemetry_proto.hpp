// RobotSample -> kurmet.v1.TelemetrySample, on the RPC thread that sends it.
#pragma once

#include <cstdint>

#include "kurmet/v1/robot_service.pb.h"
#include "server/robot_sample.hpp"

namespace kurmet::server {

/// source GROUND_TRUTH or SENSORS (never UNSPECIFIED: the service resolves it first).
v1::TelemetrySample ToProto(const RobotSample& sample, v1::TelemetrySource source,
                            std::uint64_t samples_dropped);

}  // namespace kurmet::server
