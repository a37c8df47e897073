#include "clients/kurmetctl/commands.hpp"

#include <google/longrunning/operations.grpc.pb.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/client_context.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "clients/common/hop_files.hpp"
#include "clients/common/jump_plot.hpp"
#include "clients/common/plant_options.hpp"
#include "clients/common/sequence_output.hpp"
#include "clients/kurmetctl/client_errors.hpp"
#include "clients/kurmetctl/telemetry_csv.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "kurmet/v1/robot_service.grpc.pb.h"

namespace kurmet::ctl {
namespace {

using clients::kExitError;
using clients::kExitOk;

std::mutex interrupt_mutex;
grpc::ClientContext* interrupt_context = nullptr;
std::atomic<bool> interrupt_fired{false};

std::string StateName(v1::MotionState s) {
  return EnumValueName(v1::MotionState_Name(s), "MOTION_STATE_");
}

}  // namespace

std::string EnumValueName(std::string name, const std::string& prefix) {
  if (name.rfind(prefix, 0) == 0) name = name.substr(prefix.size());
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

void SetDeadline(grpc::ClientContext& context, double seconds) {
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::duration_cast<std::chrono::system_clock::duration>(
                           std::chrono::duration<double>(seconds)));
}

int ReportError(const char* command, const GlobalOptions& g, const grpc::Status& status) {
  const RpcError error = DescribeStatus(status);
  std::cerr << "kurmetctl " << command << ": " << FormatError(error);
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE && !g.local) {
    std::cerr << " (is kurmetd running at " << g.server << "?)";
  }
  std::cerr << "\n";
  if (g.json) std::cout << ErrorJson(error) << "\n";
  return kExitError;
}

void Interrupt::Register(grpc::ClientContext* context) {
  std::lock_guard lock(interrupt_mutex);
  interrupt_context = context;
  if (interrupt_fired) context->TryCancel();
}

void Interrupt::Unregister() {
  std::lock_guard lock(interrupt_mutex);
  interrupt_context = nullptr;
}

void Interrupt::Fire() {
  std::lock_guard lock(interrupt_mutex);
  interrupt_fired = true;
  if (interrupt_context) interrupt_context->TryCancel();
}

bool Interrupt::fired() {
  return interrupt_fired;
}

int RunStatus(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g) {
  auto stub = v1::RobotService::NewStub(channel);
  grpc::ClientContext context;
  SetDeadline(context, g.timeout_s);
  v1::RobotStatus status;
  const grpc::Status rpc = stub->GetStatus(&context, v1::GetStatusRequest{}, &status);
  if (!rpc.ok()) return ReportError("status", g, rpc);
  if (g.json) {
    nlohmann::json j;
    j["backend"] = status.backend();
    j["connected"] = status.connected();
    j["motion_state"] = StateName(status.motion_state());
    j["control_period_s"] = status.control_period_s();
    j["integrator"] = status.integrator();
    j["realtime"] = status.realtime();
    j["current_sequence"] = nullptr;
    if (status.has_current_sequence()) {
      const auto& s = status.current_sequence();
      j["current_sequence"] = {{"operation", s.operation()}, {"kind", s.kind()}, {"t_s", s.t_s()}};
    }
    j["last_fault"] = nullptr;
    if (status.has_last_fault()) {
      const auto& f = status.last_fault();
      j["last_fault"] = {{"message", f.message()}, {"operation", f.operation()}, {"t_s", f.t_s()}};
    }
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "backend:      " << status.backend()
            << (status.connected() ? " (connected)" : " (NOT connected)") << "\n";
  if (!status.integrator().empty()) {
    std::cout << "integrator:   " << status.integrator() << (status.realtime() ? ", real time" : "")
              << "\n";
  }
  std::cout << "motion state: " << StateName(status.motion_state()) << "\n";
  if (status.has_current_sequence()) {
    const auto& s = status.current_sequence();
    std::cout << "sequence:     " << s.operation() << " (" << s.kind() << ") at t = " << std::fixed
              << std::setprecision(3) << s.t_s() << " s\n";
  }
  if (status.has_last_fault()) {
    const auto& f = status.last_fault();
    std::cout << "last fault:   " << f.message() << " (" << f.operation() << ", t = " << std::fixed
              << std::setprecision(3) << f.t_s() << " s)\n";
  }
  return kExitOk;
}

int RunHealth(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
              const std::string& service) {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  SetDeadline(context, g.timeout_s);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status rpc = stub->Check(&context, request, &response);
  if (!rpc.ok()) return ReportError("health", g, rpc);
  const std::string status =
      grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  if (g.json) {
    std::cout << nlohmann::json{{"service", service}, {"status", status}}.dump(2) << "\n";
  } else {
    std::cout << (service.empty() ? "server" : service) << ": " << status << "\n";
  }
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kExitOk : kExitError;
}

int RunSequence(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
                clients::SequenceCommand& c, const SequenceCommandOptions& o) {
  const char* command = c.kind->command;
  std::optional<std::string> file_error = clients::ReadFileOptions(c);
  const bool hop = clients::IsHopCommand(c);
  if (!file_error && hop) file_error = clients::LoadHopFiles(o.hop, c);
  if (file_error) {
    std::cerr << "kurmetctl " << command << ": " << *file_error << "\n";
    return clients::kExitUsage;
  }
  v1::RunSequenceRequest request;
  // Only what the user gave: the server fills in the defaults (the same as kurmet-sim's).
  clients::GivenFieldsToProto(c, request.mutable_spec());
  std::ofstream csv;
  if (!o.csv_path.empty()) {
    csv.open(o.csv_path);
    if (!csv) {
      std::cerr << "kurmetctl " << command << ": cannot write " << o.csv_path << "\n";
      return kExitError;
    }
    csv << std::setprecision(10);
    plant::WriteCsvHeader(csv);
  }
  std::vector<plant::PlantSample> plotted;  // jump --plot
  const bool plot = !o.jump_plot_path.empty();
  if (csv.is_open() || plot) {
    request.set_telemetry_decimation(1);
    request.set_telemetry_source(v1::TELEMETRY_SOURCE_GROUND_TRUTH);
  }
  const double robot_time_s = c.spec->max_robot_time_s();
  grpc::ClientContext context;
  SetDeadline(context,
              o.deadline_s > 0
                  ? o.deadline_s
                  : 60.0 + 4.0 * (std::isfinite(robot_time_s) ? std::max(0.0, robot_time_s) : 0.0));
  Interrupt::Register(&context);
  auto stub = v1::RobotService::NewStub(channel);
  auto reader = stub->RunSequence(&context, request);
  v1::SequenceUpdate update;
  clients::SequenceReport report;
  report.kind = c.kind->name;
  bool has_result = false;
  while (reader->Read(&update)) {
    switch (update.update_case()) {
      case v1::SequenceUpdate::kOperation: {
        report.operation = update.operation().name();
        v1::SequenceMetadata metadata;
        if (update.operation().metadata().UnpackTo(&metadata)) {
          report.spec = metadata.request().spec();
        }
        break;
      }
      case v1::SequenceUpdate::kSample:
        if (csv.is_open()) plant::WriteCsvRow(csv, ToPlantSample(update.sample()));
        if (plot) plotted.push_back(ToPlantSample(update.sample()));
        break;
      case v1::SequenceUpdate::kResult:
        report.result = update.result();
        has_result = true;
        break;
      case v1::SequenceUpdate::kHop:
        // Live progress; the records arrive again in the result.
        if (!g.json) {
          const v1::HopRecord& h = update.hop();
          std::cerr << "hop " << h.index() << ": height " << std::fixed << std::setprecision(3)
                    << h.height_m() << " m (reference " << h.reference_height_m() << "), velocity "
                    << h.velocity_m_s() << " m/s (reference " << h.reference_velocity_m_s()
                    << ")\n";
          std::cerr.unsetf(std::ios::floatfield);
        }
        break;
      case v1::SequenceUpdate::kJumpStep:
        if (!g.json) {
          const v1::JumpStep& j = update.jump_step();
          std::cerr << j.role() << " " << j.index() << ": height " << std::fixed
                    << std::setprecision(3) << j.height_m() << " m, velocity " << j.velocity_m_s()
                    << " m/s, peak current " << std::setprecision(0) << j.peak_current_a()
                    << " A\n";
          std::cerr.unsetf(std::ios::floatfield);
        }
        break;
      default:
        break;  // events arrive again in the result
    }
  }
  const grpc::Status rpc = reader->Finish();
  Interrupt::Unregister();
  // A hop run that ended in a fall still sent what it reached: the adaptation of the hops
  // made is written back, the plot drawn, before the error is reported.
  std::vector<std::string> notes;
  if (hop && has_result) file_error = clients::SaveHopFiles(o.hop, c, report.result, &notes);
  if (plot && has_result) {
    file_error = clients::SaveJumpPlot(o.jump_plot_path, plotted, report.result, &notes);
  }
  if (file_error) std::cerr << "kurmetctl " << command << ": " << *file_error << "\n";
  for (const std::string& note : notes) std::cerr << note << "\n";
  if (!rpc.ok()) return ReportError(command, g, rpc);
  if (!has_result) {
    std::cerr << "kurmetctl " << command << ": the server ended the call without a result\n";
    return kExitError;
  }
  if (report.result.samples_dropped() > 0) {
    std::cerr << "kurmetctl " << command << ": warning: " << report.result.samples_dropped()
              << " trajectory samples were dropped (the client read too slowly)\n";
  }
  if (g.json) {
    std::cout << clients::SequenceJson(report) << "\n";
    return file_error ? kExitError : kExitOk;
  }
  clients::PrintSequenceTable(std::cout, report);
  if (csv.is_open()) std::cout << "trajectory written to " << o.csv_path << "\n";
  return file_error ? kExitError : kExitOk;
}

int RunTelemetry(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
                 const TelemetryCommandOptions& o) {
  v1::StreamTelemetryRequest request;
  request.set_rate_hz(o.rate_hz);
  if (o.source == "ground-truth") request.set_source(v1::TELEMETRY_SOURCE_GROUND_TRUTH);
  if (o.source == "sensors") request.set_source(v1::TELEMETRY_SOURCE_SENSORS);
  std::ofstream file;
  std::ostream* out = &std::cout;
  if (!o.csv_path.empty()) {
    file.open(o.csv_path);
    if (!file) {
      std::cerr << "kurmetctl telemetry: cannot write " << o.csv_path << "\n";
      return kExitError;
    }
    out = &file;
  }
  *out << std::setprecision(10);
  grpc::ClientContext context;
  if (o.duration_s > 0) SetDeadline(context, o.duration_s);
  Interrupt::Register(&context);
  auto stub = v1::RobotService::NewStub(channel);
  auto reader = stub->StreamTelemetry(&context, request);
  // The server sends its initial metadata once it has subscribed: from then on no sample
  // is missed, and the header says so to whoever watches the file.
  reader->WaitForInitialMetadata();
  WriteTelemetryCsvHeader(*out);
  out->flush();
  v1::TelemetrySample sample;
  long count = 0;
  std::uint64_t dropped = 0;
  while (reader->Read(&sample)) {
    WriteTelemetryCsvRow(*out, sample);
    dropped = sample.samples_dropped();
    if (o.max_samples > 0 && ++count >= o.max_samples) {
      context.TryCancel();
      break;
    }
  }
  out->flush();
  const grpc::Status rpc = reader->Finish();
  Interrupt::Unregister();
  // Ending the stream is how this command ends: Ctrl-C, --duration, --max-samples.
  const bool ended_by_us =
      Interrupt::fired() || (o.max_samples > 0 && count >= o.max_samples) ||
      (o.duration_s > 0 && rpc.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED);
  if (!rpc.ok() && !ended_by_us) return ReportError("telemetry", g, rpc);
  if (dropped > 0) std::cerr << "kurmetctl telemetry: " << dropped << " samples were dropped\n";
  return kExitOk;
}

int RunStop(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g, bool estop) {
  auto stub = v1::RobotService::NewStub(channel);
  grpc::ClientContext context;
  SetDeadline(context, g.timeout_s);
  v1::StopResponse response;
  v1::StopRequest request;
  request.set_emergency(estop);
  const grpc::Status rpc = stub->Stop(&context, request, &response);
  if (!rpc.ok()) return ReportError("stop", g, rpc);
  if (g.json) {
    std::cout << nlohmann::json{{"was_running", response.was_running()},
                                {"operation", response.operation()},
                                {"motors_off", response.motors_off()}}
                     .dump(2)
              << "\n";
  } else {
    const std::string motors = response.motors_off() ? "motors off" : "motors holding";
    if (response.was_running()) {
      std::cout << "stopped " << response.operation() << "; " << motors << ", robot idle\n";
    } else {
      std::cout << "nothing was running; " << (estop ? motors + ", " : "") << "robot idle\n";
    }
  }
  return kExitOk;
}

int RunOperations(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
                  const std::string& name, bool wait) {
  auto stub = google::longrunning::Operations::NewStub(channel);
  grpc::ClientContext context;
  SetDeadline(context, g.timeout_s);
  google::protobuf::util::JsonPrintOptions print;
  print.add_whitespace = true;
  print.preserve_proto_field_names = true;
  std::string text;
  if (name.empty()) {
    google::longrunning::ListOperationsRequest request;
    google::longrunning::ListOperationsResponse response;
    const grpc::Status rpc = stub->ListOperations(&context, request, &response);
    if (!rpc.ok()) return ReportError("operations", g, rpc);
    if (g.json) {
      (void)google::protobuf::util::MessageToJsonString(response, &text, print);
      std::cout << text;
      return kExitOk;
    }
    for (const auto& op : response.operations()) {
      std::cout << op.name() << "  "
                << (!op.done()       ? "running"
                    : op.has_error() ? "ended: " + op.error().message()
                                     : "done")
                << "\n";
    }
    return kExitOk;
  }
  google::longrunning::Operation operation;
  grpc::Status rpc;
  if (wait) {
    google::longrunning::WaitOperationRequest request;
    request.set_name(name);
    request.mutable_timeout()->set_seconds(static_cast<std::int64_t>(g.timeout_s));
    rpc = stub->WaitOperation(&context, request, &operation);
  } else {
    google::longrunning::GetOperationRequest request;
    request.set_name(name);
    rpc = stub->GetOperation(&context, request, &operation);
  }
  if (!rpc.ok()) return ReportError("operations", g, rpc);
  (void)google::protobuf::util::MessageToJsonString(operation, &text, print);
  std::cout << text;
  return kExitOk;
}

}  // namespace kurmet::ctl
