// The outcome of advancing the simulation, in the way Drake's SimulatorStatus carries one:
// a reason, the time reached and a message for the failures.
#pragma once

#include <string>

namespace kurmet::plant {

struct SimulationStatus {
  enum class Reason {
    kReachedEnd,      // the tick (or interval) was integrated to its end
    kSolverFailed,    // the integrator reported an error (message says which)
    kNonFiniteState,  // the state became NaN or infinite
    kChattering,      // too many located events in one servo interval (Zeno)
  };
  Reason reason = Reason::kReachedEnd;
  double t_s = 0;       // time reached (s)
  std::string message;  // empty when ok()

  bool ok() const { return reason == Reason::kReachedEnd; }
};

/// "reached end", "solver failed", "non-finite state", "chattering".
const char* SimulationReasonName(SimulationStatus::Reason reason);

}  // namespace kurmet::plant
