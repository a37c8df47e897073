#include "server/drop_sequence.hpp"

#include <cmath>

namespace kurmet::server {

DropSequence::DropSequence(std::string operation, plant::DropSettings settings,
                           long telemetry_decimation, SampleNeeds telemetry_needs,
                           std::shared_ptr<SequenceStream> stream)
    : operation_(std::move(operation)),
      settings_(settings),
      telemetry_decimation_(telemetry_decimation),
      telemetry_needs_(telemetry_needs),
      stream_(std::move(stream)) {}

std::optional<google::protobuf::Any> DropSequence::Run(SequenceContext& context,
                                                       std::string* failure) {
  RobotBackend& backend = context.backend();
  backend_name_ = backend.name();
  plant::MotorCommand hold;
  if (const plant::RobotStatus prepared = backend.PrepareDrop(settings_, &hold); !prepared.ok) {
    *failure = "cannot prepare the drop: " + prepared.message;
    return std::nullopt;
  }
  // The loop of plant::RunDrop: observe, detect, sample, then advance one tick, with the
  // state at t = duration observed but not advanced.
  v1::DropSummary summary;
  plant::HopEventDetector detector;
  const long ticks = std::lround(settings_.duration_s / backend.control_period_s());
  for (long k = 0;; ++k) {
    const plant::TorsoObservation o = backend.ObserveTorso();
    plant::HopEvent event;
    if (detector.Update(o.t_s, o.torso_height_m, o.torso_vertical_velocity_m_s, o.feet_on_ground,
                        &event)) {
      *summary.add_events() = ToProto(event);
      stream_->PushEvent(event);
    }
    context.Sample();
    context.ReportTime(o.t_s);
    if (k == ticks) {
      summary.set_settled_torso_height_m(o.torso_height_m);
      summary.set_duration_s(o.t_s);
      break;
    }
    if (!context.Tick(hold)) return std::nullopt;
  }
  summary.set_integrator(backend.integrator());
  summary.set_samples_dropped(stream_->samples_dropped());
  google::protobuf::Any response;
  response.PackFrom(summary);
  return response;
}

google::protobuf::Any DropSequence::Metadata(v1::MotionState state, double t_s,
                                             const google::protobuf::Timestamp& start_time,
                                             const google::protobuf::Timestamp* end_time) const {
  v1::DropMetadata metadata;
  v1::TelemetrySource source = v1::TELEMETRY_SOURCE_UNSPECIFIED;
  if (telemetry_needs_.ground_truth) source = v1::TELEMETRY_SOURCE_GROUND_TRUTH;
  if (telemetry_needs_.sensors) source = v1::TELEMETRY_SOURCE_SENSORS;
  *metadata.mutable_settings() = ToProto(settings_, telemetry_decimation_, source);
  metadata.set_state(state);
  metadata.set_t_s(t_s);
  *metadata.mutable_start_time() = start_time;
  if (end_time) *metadata.mutable_end_time() = *end_time;
  metadata.set_backend(backend_name_);
  google::protobuf::Any any;
  any.PackFrom(metadata);
  return any;
}

v1::HopEvent ToProto(const plant::HopEvent& event) {
  v1::HopEvent e;
  switch (event.kind) {
    case plant::HopEvent::Kind::kTouchdown:
      e.set_kind(v1::HOP_EVENT_KIND_TOUCHDOWN);
      break;
    case plant::HopEvent::Kind::kLiftoff:
      e.set_kind(v1::HOP_EVENT_KIND_LIFTOFF);
      break;
    case plant::HopEvent::Kind::kTof:
      e.set_kind(v1::HOP_EVENT_KIND_TOF);
      break;
  }
  e.set_t_s(event.t_s);
  e.set_torso_height_m(event.torso_height_m);
  return e;
}

v1::DropRequest ToProto(const plant::DropSettings& settings, long telemetry_decimation,
                        v1::TelemetrySource source) {
  v1::DropRequest r;
  r.set_torso_height_m(settings.torso_height_m);
  r.set_thigh_deg(settings.thigh_deg);
  r.set_shank_deg(settings.shank_deg);
  r.set_duration_s(settings.duration_s);
  r.set_telemetry_decimation(static_cast<std::uint32_t>(telemetry_decimation));
  r.set_telemetry_source(source);
  return r;
}

}  // namespace kurmet::server
