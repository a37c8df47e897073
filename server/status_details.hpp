// Errors the service returns: a canonical gRPC code with exactly one google.rpc.ErrorInfo
// detail (AIP-193), carried in the standard grpc-status-details-bin trailer so that any gRPC
// client can decode the reason and its metadata.
#pragma once

#include <grpcpp/support/status.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "google/rpc/status.pb.h"
#include "server/bounded_text.hpp"

namespace kurmet::server {

/// ErrorInfo.domain of every error this service reports.
inline constexpr char kErrorDomain[] = "kurmet.v1";

/// ErrorInfo.reason values (UPPER_SNAKE, stable: clients may branch on them).
namespace reason {
inline constexpr char kFieldOutOfRange[] = "FIELD_OUT_OF_RANGE";
inline constexpr char kUnknownEnumValue[] = "UNKNOWN_ENUM_VALUE";
inline constexpr char kUnsupportedByBackend[] = "UNSUPPORTED_BY_BACKEND";
inline constexpr char kRobotBusy[] = "ROBOT_BUSY";
inline constexpr char kStopped[] = "STOPPED";
inline constexpr char kClientCancelled[] = "CLIENT_CANCELLED";
inline constexpr char kDeadlineExceeded[] = "DEADLINE_EXCEEDED";
inline constexpr char kServerShuttingDown[] = "SERVER_SHUTTING_DOWN";
inline constexpr char kRobotFault[] = "ROBOT_FAULT";
/// The link to the robot was lost (the Galil's watchdog stops its motors); the next
/// sequence reconnects.
inline constexpr char kRobotDisconnected[] = "ROBOT_DISCONNECTED";
/// An emergency stop turned the motors off.
inline constexpr char kEmergencyStop[] = "EMERGENCY_STOP";
inline constexpr char kControllerFault[] = "CONTROLLER_FAULT";
inline constexpr char kServerRestarted[] = "SERVER_RESTARTED";
inline constexpr char kOperationNotFound[] = "OPERATION_NOT_FOUND";
inline constexpr char kOperationRunning[] = "OPERATION_RUNNING";
inline constexpr char kQueueFull[] = "QUEUE_FULL";
inline constexpr char kJobFailed[] = "JOB_FAILED";
inline constexpr char kJobCancelled[] = "JOB_CANCELLED";
inline constexpr char kTokenMissing[] = "TOKEN_MISSING";
inline constexpr char kTokenInvalid[] = "TOKEN_INVALID";
}  // namespace reason

/// A request the service refuses or a sequence that did not finish; domain kErrorDomain.
struct ServiceError {
  grpc::StatusCode code = grpc::StatusCode::UNKNOWN;
  std::string reason;
  std::string message;
  std::map<std::string, std::string> metadata;  // every variable the message mentions
};

/// google.rpc.Status{code, message, details = [ErrorInfo]}: what Operation.error holds. The
/// message and every metadata value pass through BoundedText (kMessageLimit,
/// kMetadataLimit), whatever they quote: no error can overflow the trailer.
google::rpc::Status ToRpcStatus(const ServiceError& error);
/// The same as a grpc::Status, the ErrorInfo in its binary details.
grpc::Status ToGrpcStatus(const ServiceError& error);
/// Reads back what ToRpcStatus wrote (an Operation loaded from disk, a client's view).
ServiceError FromRpcStatus(const google::rpc::Status& status);

/// INVALID_ARGUMENT / FIELD_OUT_OF_RANGE from SequenceSpec::Check-style problems
/// ("field: value is outside the allowed range [lo, hi] unit"): metadata "field" is the
/// first field at fault, "fields" all of them; the message lists every problem, each
/// bounded to kProblemShown bytes (a problem may quote the request).
std::optional<ServiceError> InvalidArgumentFromProblems(const std::vector<std::string>& problems);

/// INVALID_ARGUMENT naming one field.
ServiceError InvalidField(const std::string& field, const std::string& reason_code,
                          const std::string& message);

/// How many bytes of one spec problem a message quotes.
inline constexpr std::size_t kProblemShown = 320;

/// BoundedText(text, max_chars): what an error message quotes of a request (a loader's
/// message), so that an unbounded input cannot overflow the trailer.
std::string Shortened(const std::string& text, std::size_t max_chars);

/// NOT_FOUND / OPERATION_NOT_FOUND: "no <what> named '<name>'", the name as ShortName
/// shows it (metadata "operation" the same).
grpc::Status NotFoundStatus(const std::string& what, const std::string& name);

/// "INVALID_ARGUMENT", "ABORTED", ...: the canonical name of a code.
const char* StatusCodeName(grpc::StatusCode code);

}  // namespace kurmet::server
