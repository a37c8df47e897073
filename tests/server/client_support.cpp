#include "tests/server/client_support.hpp"

#include "google/rpc/error_info.pb.h"
#include "google/rpc/status.pb.h"
#include "plant/plant_config.hpp"

namespace kurmet::testing {

ErrorInfoView ErrorInfoOf(const google::rpc::Status& status) {
  ErrorInfoView view;
  for (const auto& detail : status.details()) {
    google::rpc::ErrorInfo info;
    if (!detail.UnpackTo(&info)) continue;
    ++view.details;
    view.reason = info.reason();
    view.domain = info.domain();
    view.metadata.insert(info.metadata().begin(), info.metadata().end());
  }
  return view;
}

ErrorInfoView ErrorInfoOf(const grpc::Status& status) {
  google::rpc::Status details;
  if (status.error_details().empty() || !details.ParseFromString(status.error_details())) return {};
  return ErrorInfoOf(details);
}

void SetDeadline(grpc::ClientContext& context, std::chrono::milliseconds from_now) {
  context.set_deadline(std::chrono::system_clock::now() + from_now);
}

SequenceCall CallSequence(v1::RobotService::Stub& stub, const v1::RunSequenceRequest& request,
                          grpc::ClientContext* context) {
  grpc::ClientContext own;
  if (!context) {
    SetDeadline(own, std::chrono::milliseconds(120'000));
    context = &own;
  }
  SequenceCall call;
  auto reader = stub.RunSequence(context, request);
  v1::SequenceUpdate update;
  while (reader->Read(&update)) {
    call.updates.push_back(update);
    switch (update.update_case()) {
      case v1::SequenceUpdate::kOperation:
        call.operation = update.operation().name();
        break;
      case v1::SequenceUpdate::kEvent:
        call.events.push_back(update.event());
        break;
      case v1::SequenceUpdate::kSample:
        call.samples.push_back(update.sample());
        break;
      case v1::SequenceUpdate::kResult:
        call.has_result = true;
        call.result = update.result();
        break;
      default:
        break;
    }
  }
  call.status = reader->Finish();
  return call;
}

v1::RobotStatus GetStatus(v1::RobotService::Stub& stub) {
  grpc::ClientContext context;
  SetDeadline(context, kCallDeadline);
  v1::RobotStatus status;
  const grpc::Status rpc = stub.GetStatus(&context, v1::GetStatusRequest{}, &status);
  if (!rpc.ok()) throw std::runtime_error("GetStatus failed: " + rpc.error_message());
  return status;
}

bool WaitUntilRunning(v1::RobotService::Stub& stub, double min_t_s, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const v1::RobotStatus status = GetStatus(stub);
    if (status.motion_state() == v1::MOTION_STATE_RUNNING && status.has_current_sequence() &&
        status.current_sequence().t_s() >= min_t_s) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TelemetryRecorder::TelemetryRecorder(v1::RobotService::Stub& stub, double rate_hz,
                                     v1::TelemetrySource source) {
  v1::StreamTelemetryRequest request;
  request.set_rate_hz(rate_hz);
  request.set_source(source);
  auto reader = std::shared_ptr(stub.StreamTelemetry(&context_, request));
  // Wait for the call to be established before the test goes on, so no sample is missed.
  reader->WaitForInitialMetadata();
  thread_ = std::thread([this, reader] {
    v1::TelemetrySample sample;
    while (reader->Read(&sample)) {
      std::lock_guard lock(mutex_);
      samples_.push_back(sample);
    }
    status_ = reader->Finish();
    ended_ = true;
  });
}

TelemetryRecorder::~TelemetryRecorder() {
  Stop();
}

grpc::Status TelemetryRecorder::Stop() {
  if (thread_.joinable()) {
    if (!ended_) context_.TryCancel();
    thread_.join();
  }
  return status_;
}

bool TelemetryRecorder::WaitEnded(std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ended_ && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return ended_;
}

std::vector<v1::TelemetrySample> TelemetryRecorder::samples() const {
  std::lock_guard lock(mutex_);
  return samples_;
}

v1::RunSequenceRequest DropRequest(const control::DropSpec& spec) {
  v1::RunSequenceRequest request;
  v1::DropSpec* drop = request.mutable_spec()->mutable_drop();
  drop->set_torso_height_m(spec.torso_height_m);
  drop->set_thigh_deg(spec.thigh_deg);
  drop->set_shank_deg(spec.shank_deg);
  drop->set_duration_s(spec.duration_s);
  return request;
}

v1::RunSequenceRequest DropRequest(double duration_s) {
  v1::RunSequenceRequest request;
  request.mutable_spec()->mutable_drop()->set_duration_s(duration_s);
  return request;
}

ReferenceDropRun ReferenceDrop(const control::DropSpec& spec,
                               std::vector<plant::PlantSample>* samples) {
  auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  std::function<void(const plant::PlantSample&)> on_sample;
  // Only when asked: sampling evaluates the plant, and the plain run must stay plain.
  if (samples) on_sample = [&](const plant::PlantSample& s) { samples->push_back(s); };
  control::DropController controller(spec);
  ReferenceDropRun reference;
  reference.run =
      control::RunOnSimulatedRobot(model, plant::NamedIntegrator("default"), controller, on_sample);
  reference.settled_torso_height_m = controller.settled_torso_height_m();
  return reference;
}

}  // namespace kurmet::testing
