#include "server/robot_service.hpp"

#include <cmath>
#include <sstream>

#include "server/call_end.hpp"
#include "server/request_log.hpp"
#include "server/sequence_proto.hpp"
#include "server/status_details.hpp"
#include "server/telemetry_proto.hpp"

namespace kurmet::server {
namespace {

// A sequence's own samples queued for its stream before new ones are dropped: 16 s at full
// rate, about 5 MB.
constexpr std::size_t kSequenceStreamSampleCapacity = 16384;
// Samples queued per StreamTelemetry call before its oldest are dropped.
constexpr std::size_t kTelemetrySampleCapacity = 1024;
// Longest decimation a sequence may ask for (one sample a minute at 1 kHz).
constexpr std::uint32_t kMaxTelemetryDecimation = 60000;
// How often a streaming handler looks at its call while nothing else happens.
constexpr std::chrono::milliseconds kPollInterval{20};
// Longest a Stop waits for the robot to report idle when the call has no deadline.
constexpr std::chrono::seconds kStopWaitLimit{30};
// The slowest telemetry stream: one sample a minute.
constexpr double kMinTelemetryRateHz = 1.0 / 60.0;

// UNSPECIFIED resolved to the backend's richest source; an unknown value or one the
// backend cannot give is an error naming the field.
std::optional<ServiceError> ResolveSource(int value, const char* field, bool has_ground_truth,
                                          v1::TelemetrySource* source) {
  if (!v1::TelemetrySource_IsValid(value)) {
    std::ostringstream m;
    m << value << " is not a TelemetrySource; allowed " << v1::TELEMETRY_SOURCE_UNSPECIFIED
      << " (UNSPECIFIED), " << v1::TELEMETRY_SOURCE_GROUND_TRUTH << " (GROUND_TRUTH), "
      << v1::TELEMETRY_SOURCE_SENSORS << " (SENSORS)";
    return InvalidField(field, reason::kUnknownEnumValue, m.str());
  }
  *source = static_cast<v1::TelemetrySource>(value);
  if (*source == v1::TELEMETRY_SOURCE_UNSPECIFIED) {
    *source = has_ground_truth ? v1::TELEMETRY_SOURCE_GROUND_TRUTH : v1::TELEMETRY_SOURCE_SENSORS;
  }
  if (*source == v1::TELEMETRY_SOURCE_GROUND_TRUTH && !has_ground_truth) {
    return ServiceError{grpc::StatusCode::FAILED_PRECONDITION,
                        reason::kUnsupportedByBackend,
                        std::string(field) + ": GROUND_TRUTH exists only on the simulated robot",
                        {{"field", field}}};
  }
  return std::nullopt;
}

SampleNeeds NeedsFor(v1::TelemetrySource source) {
  SampleNeeds needs;
  needs.ground_truth = source == v1::TELEMETRY_SOURCE_GROUND_TRUTH;
  needs.sensors = source == v1::TELEMETRY_SOURCE_SENSORS;
  return needs;
}

// Why the call went away (server/call_end.hpp).
StopReason CallEndReason(const grpc::ServerContext& context,
                         std::chrono::system_clock::time_point call_start) {
  return ClassifyCallEnd(context.deadline(), call_start, std::chrono::system_clock::now());
}

}  // namespace

class RobotServiceImpl::StreamGuard {
 public:
  explicit StreamGuard(RobotServiceImpl& service) : service_(service) {
    std::lock_guard lock(service_.streams_mutex_);
    ++service_.active_streams_;
  }
  ~StreamGuard() {
    {
      std::lock_guard lock(service_.streams_mutex_);
      --service_.active_streams_;
    }
    service_.streams_ended_.notify_all();
  }

 private:
  RobotServiceImpl& service_;
};

bool RobotServiceImpl::WaitForStreamsToEnd(std::chrono::system_clock::time_point deadline) {
  std::unique_lock lock(streams_mutex_);
  return streams_ended_.wait_until(lock, deadline, [&] { return active_streams_ == 0; });
}

grpc::Status RobotServiceImpl::GetStatus(grpc::ServerContext* context,
                                         const v1::GetStatusRequest* /*request*/,
                                         v1::RobotStatus* response) {
  RequestLog log("GetStatus", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  *response = owner_.Status();
  return log.Done(grpc::Status::OK);
}

grpc::Status RobotServiceImpl::RunSequence(grpc::ServerContext* context,
                                           const v1::RunSequenceRequest* request,
                                           grpc::ServerWriter<v1::SequenceUpdate>* writer) {
  RequestLog log("RunSequence", context);
  if (auto refused = auth_.Refusal(*context, Access::kMotion)) return log.Done(*refused);
  const StreamGuard guard(*this);
  std::string note;
  const grpc::Status status = StreamSequence(context, *request, writer, &note);
  return log.Done(status, note);
}

grpc::Status RobotServiceImpl::StreamSequence(grpc::ServerContext* context,
                                              const v1::RunSequenceRequest& request,
                                              grpc::ServerWriter<v1::SequenceUpdate>* writer,
                                              std::string* note) {
  const auto call_start = std::chrono::system_clock::now();
  v1::TelemetrySource source;
  if (auto error = ResolveSource(request.telemetry_source(), "telemetry_source",
                                 owner_.has_ground_truth(), &source)) {
    return ToGrpcStatus(*error);
  }
  if (request.telemetry_decimation() > kMaxTelemetryDecimation) {
    std::ostringstream m;
    m << request.telemetry_decimation() << " is outside the allowed range [0, "
      << kMaxTelemetryDecimation << "] ticks";
    return ToGrpcStatus(InvalidField("telemetry_decimation", reason::kFieldOutOfRange, m.str()));
  }
  ParsedSpec parsed;
  if (auto error = SpecFromProto(request.spec(), &parsed)) return ToGrpcStatus(*error);
  // Prepare's problems (files, JSON) come again from Check, with its own.
  parsed.spec->Prepare({&owner_.model(), config_dir_});
  if (auto error = SpecProblems(*parsed.kind, parsed.spec->Check(owner_.model()))) {
    return ToGrpcStatus(*error);
  }

  auto job = std::make_shared<SequenceJob>();
  job->operation = operations_.NewName(parsed.kind->command);
  job->kind = parsed.kind;
  job->spec = std::move(parsed.spec);
  SpecToProto(*job->kind, *job->spec, job->request.mutable_spec());
  job->request.set_telemetry_decimation(request.telemetry_decimation());
  job->request.set_telemetry_source(source);
  job->stream_decimation = request.telemetry_decimation();
  job->stream_needs = NeedsFor(source);
  job->stream = std::make_shared<SequenceStream>(kSequenceStreamSampleCapacity);
  const std::string name = job->operation;
  auto started = owner_.Start(job);
  if (auto* error = std::get_if<ServiceError>(&started)) return ToGrpcStatus(*error);
  *note = name;

  bool call_gone = false;
  // The first message is the Operation as accepted, so the client can Get/Wait/Cancel it.
  v1::SequenceUpdate first;
  *first.mutable_operation() = std::get<google::longrunning::Operation>(started);
  if (!writer->Write(first)) {
    owner_.Stop(CallEndReason(*context, call_start), name);
    call_gone = true;
  }

  std::vector<SequenceStream::Item> items;
  SequenceOutcome outcome;
  for (;;) {
    items.clear();
    const bool finished = job->stream->Wait(kPollInterval, &items, &outcome);
    for (const auto& item : items) {
      if (call_gone) break;
      v1::SequenceUpdate update;
      if (const auto* event = std::get_if<control::HopEvent>(&item)) {
        *update.mutable_event() = ToProto(*event);
      } else if (const auto* step = std::get_if<StepUpdate>(&item)) {
        update = **step;
      } else {
        *update.mutable_sample() =
            ToProto(*std::get<SharedSample>(item), source, job->stream->samples_dropped());
      }
      if (!writer->Write(update)) {
        owner_.Stop(CallEndReason(*context, call_start), name);
        call_gone = true;
      }
    }
    if (finished) break;
    if (!call_gone && context->IsCancelled()) {
      // The client cancelled or its deadline passed: end the sequence, motors holding.
      owner_.Stop(CallEndReason(*context, call_start), name);
      call_gone = true;
    }
  }
  if (outcome.error) {
    if (outcome.partial_response && !call_gone) {
      v1::SequenceUpdate partial;
      outcome.partial_response->UnpackTo(partial.mutable_result());
      writer->Write(partial);
    }
    return ToGrpcStatus(*outcome.error);
  }
  v1::SequenceUpdate last;
  outcome.response.UnpackTo(last.mutable_result());
  writer->Write(last);
  return grpc::Status::OK;
}

grpc::Status RobotServiceImpl::StreamTelemetry(grpc::ServerContext* context,
                                               const v1::StreamTelemetryRequest* request,
                                               grpc::ServerWriter<v1::TelemetrySample>* writer) {
  RequestLog log("StreamTelemetry", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  const StreamGuard guard(*this);
  std::string note;
  const grpc::Status status = RunTelemetry(context, *request, writer, &note);
  return log.Done(status, note);
}

grpc::Status RobotServiceImpl::RunTelemetry(grpc::ServerContext* context,
                                            const v1::StreamTelemetryRequest& request,
                                            grpc::ServerWriter<v1::TelemetrySample>* writer,
                                            std::string* note) {
  const double max_rate_hz = 1.0 / owner_.control_period_s();
  // At least a sample a minute: a smaller rate would round to more ticks between samples
  // than the decimation holds (1e-300 Hz streamed every tick).
  if (!(request.rate_hz() >= kMinTelemetryRateHz && request.rate_hz() <= max_rate_hz)) {
    std::ostringstream m;
    m << request.rate_hz() << " is outside the allowed range [" << kMinTelemetryRateHz << ", "
      << max_rate_hz << "] Hz";
    return ToGrpcStatus(InvalidField("rate_hz", reason::kFieldOutOfRange, m.str()));
  }
  v1::TelemetrySource source;
  if (auto error = ResolveSource(request.source(), "source", owner_.has_ground_truth(), &source)) {
    return ToGrpcStatus(*error);
  }
  const long decimation = std::max(1L, std::lround(max_rate_hz / request.rate_hz()));
  auto subscription = hub_.Subscribe(decimation, NeedsFor(source), kTelemetrySampleCapacity);
  // Tells the client the stream is established (subscribed) before any sample exists.
  writer->SendInitialMetadata();
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;
  for (;;) {
    SharedSample sample;
    if (subscription->Pop(std::chrono::milliseconds(100), &sample, &dropped)) {
      if (!writer->Write(ToProto(*sample, source, dropped))) break;  // the client is gone
      ++sent;
    } else if (subscription->closed()) {
      break;  // server shutdown: the stream ends OK
    }
    if (context->IsCancelled()) break;
  }
  *note = std::to_string(sent) + " samples sent, " + std::to_string(dropped) + " dropped";
  if (context->IsCancelled()) {
    return grpc::Status(grpc::StatusCode::CANCELLED, "telemetry stream cancelled by the client");
  }
  return grpc::Status::OK;
}

grpc::Status RobotServiceImpl::Stop(grpc::ServerContext* context, const v1::StopRequest* request,
                                    v1::StopResponse* response) {
  RequestLog log("Stop", context);
  if (auto refused = auth_.Refusal(*context, Access::kMotion)) return log.Done(*refused);
  RobotOwner::EmergencyStopRequest emergency;
  if (request->emergency()) emergency = owner_.EmergencyStop();
  const std::optional<std::string> stopped =
      request->emergency() ? emergency.stopped : owner_.Stop(StopReason::kStopRequest);
  const auto deadline =
      std::min(context->deadline(), std::chrono::system_clock::now() + kStopWaitLimit);
  // An emergency stop returns once the control thread has acted on it, with what it did.
  std::optional<bool> motors_off = false;
  if (request->emergency()) motors_off = owner_.WaitMotorsOff(emergency.request, deadline);
  if (!motors_off || !owner_.WaitIdle(deadline)) {
    return log.Done(ToGrpcStatus(ServiceError{
        grpc::StatusCode::DEADLINE_EXCEEDED,
        reason::kDeadlineExceeded,
        "the robot did not report idle before the deadline; the stop is still in progress",
        {{"operation", stopped.value_or("")}}}));
  }
  response->set_was_running(stopped.has_value());
  response->set_motors_off(*motors_off);
  if (stopped) response->set_operation(*stopped);
  return log.Done(grpc::Status::OK, stopped ? "stopped " + *stopped : "nothing was running");
}

}  // namespace kurmet::server
