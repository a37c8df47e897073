// Why a streaming call went away: its deadline passed, or its client cancelled it.
//
// A client's deadline passes before the server's: the server's deadline is the time the
// call arrived plus the timeout the client sent, so it is later by the time the request
// took to arrive (and by any skew of the conversion between gRPC's monotonic clock and the
// system clock). When the client's deadline passes, its library cancels the call, and the
// server sees the same HTTP/2 RST_STREAM (CANCEL) as for a deliberate cancel; gRPC itself
// tells the two apart by the server's deadline alone, and so calls a deadline a cancel
// whenever the cancel outruns the request's latency, as it can on a loaded machine. A call that
// goes away within a short window before the server's deadline has therefore reached its
// deadline. The window is the shorter of kMaxDeadlineSkew and kDeadlineSkewFraction of the
// call's timeout, so that a cancel early in a short call stays a cancel.
#pragma once

#include <chrono>

#include "server/robot_owner.hpp"

namespace kurmet::server {

inline constexpr std::chrono::milliseconds kMaxDeadlineSkew{500};
inline constexpr double kDeadlineSkewFraction = 0.25;

/// kDeadlineExceeded or kClientCancelled for a call with this deadline (time_point::max():
/// none), accepted at call_start, that went away at now.
StopReason ClassifyCallEnd(std::chrono::system_clock::time_point deadline,
                           std::chrono::system_clock::time_point call_start,
                           std::chrono::system_clock::time_point now);

}  // namespace kurmet::server
